#include "debrisflow/reporting/run_summary.hpp"

#include <fstream>
#include <stdexcept>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "debrisflow/core/atomic_file.hpp"

namespace debrisflow {

// the implicit viscous solves, the releases and the inflows of summary.json: keys = member names
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ViscousSolveSummary, solves, iterations_per_solve, unconverged)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DensityExtreme, t_s, deviation, where)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SurgeSummary, name, start_s, particles, requested_volume_m3, volume_m3, started)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(InflowSummary, name, hydrograph_volume_m3, due_volume_m3, injected_volume_m3,
                                   peak_discharge_m3s, velocity_ms, slabs, particles)


using nlohmann::json;

namespace {

// Optional values: null in the file when absent (a missing key reads as absent too).
template <class T>
json opt(const std::optional<T>& v) {
    return v ? json(*v) : json(nullptr);
}
template <class T>
void get_opt(const json& j, const char* key, std::optional<T>& v);
// Plain values: a missing key keeps the default. A value of another type (a hand-edited file)
// names its key (the library's message named neither key nor file; read_run_summary() adds the file).
template <class T>
void get(const json& j, const char* key, T& v) {
    if (!j.contains(key) || j[key].is_null()) return;
    try {
        v = j[key].get<T>();
    } catch (const json::exception&) {
        throw std::runtime_error(std::string("key '") + key + "': expected a " +
                                 (std::is_same_v<T, std::string> ? "string" : std::is_arithmetic_v<T> ? "number" : "value of its kind") +
                                 ", got " + j[key].dump());
    }
}
template <class T>
void get_opt(const json& j, const char* key, std::optional<T>& v) {
    v.reset();
    if (!j.contains(key) || j[key].is_null()) return;
    T value{};
    get(j, key, value);
    v = value;
}

json points_json(const std::vector<MapPoint>& pts) {
    json a = json::array();
    for (const auto& p : pts) a.push_back({p[0], p[1]});
    return a;
}
std::vector<MapPoint> points_of(const json& a) {
    std::vector<MapPoint> v;
    for (const auto& p : a) v.push_back({p[0].get<double>(), p[1].get<double>()});
    return v;
}

json section_json(const SectionSummary& s) {
    return {{"name", s.name},
            {"peak_discharge_m3s", s.peak_discharge_m3s},
            {"time_of_peak_s", s.peak_discharge_m3s > 0 ? json(s.time_of_peak_s) : json(nullptr)},  // (no flow: no time)
            {"volume_m3", s.volume_m3},
            {"threshold_m3s", s.threshold_m3s},
            {"max_flow_depth_m", s.max_flow_depth_m},
            {"max_velocity_ms", s.max_velocity_ms},
            {"arrival_time_s", opt(s.arrival_time_s)},
            {"filtered_peak_discharge_m3s", opt(s.filtered_peak_discharge_m3s)},
            {"time_of_filtered_peak_s", opt(s.time_of_filtered_peak_s)},
            {"discharge_window_s", opt(s.discharge_window_s)}};
}
SectionSummary section_of(const json& j) {
    SectionSummary s;
    get(j, "name", s.name);
    get(j, "peak_discharge_m3s", s.peak_discharge_m3s);
    get(j, "time_of_peak_s", s.time_of_peak_s);
    get(j, "volume_m3", s.volume_m3);
    get(j, "threshold_m3s", s.threshold_m3s);
    get(j, "max_flow_depth_m", s.max_flow_depth_m);
    get(j, "max_velocity_ms", s.max_velocity_ms);
    get_opt(j, "arrival_time_s", s.arrival_time_s);
    get_opt(j, "filtered_peak_discharge_m3s", s.filtered_peak_discharge_m3s);
    get_opt(j, "time_of_filtered_peak_s", s.time_of_filtered_peak_s);
    get_opt(j, "discharge_window_s", s.discharge_window_s);
    return s;
}

json structure_json(const StructureSummary& s) {
    json e{{"name", s.name},
           {"type", s.type},
           {"peak_force_N", opt(s.peak_force_N)},
           {"peak_pressure_Pa", opt(s.peak_pressure_Pa)},
           {"time_of_peak_s", opt(s.time_of_peak_s)},
           {"time_of_peak_pressure_s", opt(s.time_of_peak_pressure_s)},
           {"face_area_m2", opt(s.face_area_m2)},
           {"retained_volume_m3", opt(s.retained_volume_m3)},
           {"mean_deposit_depth_m", opt(s.mean_deposit_depth_m)}};
    if (!s.pressure_points.empty()) {
        json pts = json::array();
        for (const auto& p : s.pressure_points)
            pts.push_back({{"name", p.name},
                           {"peak_pressure_Pa", p.peak_pressure_Pa},
                           {"time_of_peak_s", p.peak_pressure_Pa > 0 ? json(p.time_of_peak_s) : json(nullptr)},  // (never wetted: no time)
                           {"area_m2", opt(p.area_m2)},
                           {"covered_area_m2", opt(p.covered_area_m2)},
                           {"filtered_peak_pressure_Pa", opt(p.filtered_peak_pressure_Pa)},
                           {"time_of_filtered_peak_s", opt(p.time_of_filtered_peak_s)}});
        e["pressure_points"] = pts;
    }
    if (s.design) {
        const DesignLoadSummary& d = *s.design;
        json f = json::array();
        for (const auto& x : d.formulas)
            f.push_back({{"name", x.load.name}, {"pressure_Pa", x.load.pressure_Pa}, {"force_N", x.load.force_N},
                         {"sph_force_ratio", x.force_ratio}});
        e["design"] = {{"filter_window_s", d.filter_window_s},
                       {"filtered_peak_force_N", d.filtered_peak_force_N},
                       {"time_of_filtered_peak_s", d.time_of_filtered_peak_s},
                       {"approach_section", d.approach_section},
                       {"approach_distance_m", d.approach_distance_m},
                       {"approach_time_s", d.approach_time_s},
                       {"approach_depth_m", d.approach.depth_m},
                       {"approach_velocity_ms", d.approach.velocity_ms},
                       {"approach_width_m", d.approach.width_m},
                       {"face_pressure_Pa", d.face_pressure_Pa},
                       {"formulas", f}};
    }
    return e;
}
StructureSummary structure_of(const json& j) {
    StructureSummary s;
    get(j, "name", s.name);
    get(j, "type", s.type);
    get_opt(j, "peak_force_N", s.peak_force_N);
    get_opt(j, "peak_pressure_Pa", s.peak_pressure_Pa);
    get_opt(j, "time_of_peak_s", s.time_of_peak_s);
    get_opt(j, "time_of_peak_pressure_s", s.time_of_peak_pressure_s);
    get_opt(j, "face_area_m2", s.face_area_m2);
    get_opt(j, "retained_volume_m3", s.retained_volume_m3);
    get_opt(j, "mean_deposit_depth_m", s.mean_deposit_depth_m);
    if (j.contains("pressure_points"))
        for (const auto& p : j["pressure_points"]) {
            PressurePointSummary q;
            get(p, "name", q.name);
            get(p, "peak_pressure_Pa", q.peak_pressure_Pa);
            get(p, "time_of_peak_s", q.time_of_peak_s);
            get_opt(p, "area_m2", q.area_m2);
            get_opt(p, "covered_area_m2", q.covered_area_m2);
            get_opt(p, "filtered_peak_pressure_Pa", q.filtered_peak_pressure_Pa);
            get_opt(p, "time_of_filtered_peak_s", q.time_of_filtered_peak_s);
            s.pressure_points.push_back(q);
        }
    if (j.contains("design") && j["design"].is_object()) {
        const json& e = j["design"];
        DesignLoadSummary d;
        get(e, "filter_window_s", d.filter_window_s);
        get(e, "filtered_peak_force_N", d.filtered_peak_force_N);
        get(e, "time_of_filtered_peak_s", d.time_of_filtered_peak_s);
        get(e, "approach_section", d.approach_section);
        get(e, "approach_distance_m", d.approach_distance_m);
        get(e, "approach_time_s", d.approach_time_s);
        get(e, "approach_depth_m", d.approach.depth_m);
        get(e, "approach_velocity_ms", d.approach.velocity_ms);
        get(e, "approach_width_m", d.approach.width_m);
        get(e, "face_pressure_Pa", d.face_pressure_Pa);
        if (e.contains("formulas"))
            for (const auto& x : e["formulas"]) {
                DesignLoadSummary::Formula f;
                get(x, "name", f.load.name);
                get(x, "pressure_Pa", f.load.pressure_Pa);
                get(x, "force_N", f.load.force_N);
                get(x, "sph_force_ratio", f.force_ratio);
                d.formulas.push_back(f);
            }
        s.design = d;
    }
    return s;
}

json terrain_json(const TerrainSummary& t) {
    json st = json::array();
    for (const auto& b : t.structures) {
        json e{{"name", b.name}, {"type", b.type}};
        if (b.body) {
            e["body"] = *b.body;
            e["particles"] = b.particles;
            e["crest_elevation_m"] = b.crest_elevation_m;
            e["thickness_m"] = b.thickness_m;
        }
        if (b.face_area_m2) e["face_area_m2"] = *b.face_area_m2;
        if (b.downstream_normal) e["downstream_normal"] = *b.downstream_normal;
        if (b.target_elevation_m) e["target_elevation_m"] = *b.target_elevation_m;
        if (b.cut_m3) e["cut_m3"] = *b.cut_m3;
        if (b.fill_m3) e["fill_m3"] = *b.fill_m3;
        st.push_back(e);
    }
    const ReleaseSummary& r = t.release;
    return {{"dem", t.dem},
            {"crs", t.crs},
            {"origin_m", t.origin_m},
            {"columns", t.columns},
            {"terrain_particles", t.terrain_particles},
            {"terrain_layers", t.terrain_layers},
            {"release",
             {{"particles", r.particles},
              {"area_m2", r.area_m2},
              {"depth_m", r.depth_m},
              {"requested_volume_m3", r.requested_volume_m3},
              {"realised_volume_m3", r.realised_volume_m3},
              {"max_height_m", r.max_height_m}}},
            {"structures", st},
            {"warnings", t.warnings}};
}
TerrainSummary terrain_of(const json& j) {
    TerrainSummary t;
    get(j, "dem", t.dem);
    get(j, "crs", t.crs);
    get(j, "origin_m", t.origin_m);
    get(j, "columns", t.columns);
    get(j, "terrain_particles", t.terrain_particles);
    get(j, "terrain_layers", t.terrain_layers);
    if (j.contains("release")) {
        const json& r = j["release"];
        get(r, "particles", t.release.particles);
        get(r, "area_m2", t.release.area_m2);
        get(r, "depth_m", t.release.depth_m);
        get(r, "requested_volume_m3", t.release.requested_volume_m3);
        get(r, "realised_volume_m3", t.release.realised_volume_m3);
        get(r, "max_height_m", t.release.max_height_m);
    }
    if (j.contains("structures"))
        for (const auto& e : j["structures"]) {
            BuiltSummary b;
            get(e, "name", b.name);
            get(e, "type", b.type);
            get_opt(e, "body", b.body);
            get(e, "particles", b.particles);
            get(e, "crest_elevation_m", b.crest_elevation_m);
            get(e, "thickness_m", b.thickness_m);
            get_opt(e, "face_area_m2", b.face_area_m2);
            get_opt(e, "downstream_normal", b.downstream_normal);
            get_opt(e, "target_elevation_m", b.target_elevation_m);
            get_opt(e, "cut_m3", b.cut_m3);
            get_opt(e, "fill_m3", b.fill_m3);
            t.structures.push_back(b);
        }
    get(j, "warnings", t.warnings);
    return t;
}

}  // namespace

std::vector<std::string> RunSummary::loaded_structures() const {
    std::vector<std::string> names;
    for (const auto& st : structures)
        if (st.peak_force_N && *st.peak_force_N > 0) names.push_back(st.name);
    return names;
}

const StructureSummary* RunSummary::structure(const std::string& name) const {
    for (const auto& s : structures)
        if (s.name == name) return &s;
    return nullptr;
}

void to_json(json& j, const RunSummary& s) {
    j = json::object();
    j["case"] = s.case_name;
    j["case_file"] = s.case_file;
    j["status"] = s.status;
    if (s.error) j["error"] = *s.error;
    j["particles"] = {{"fluid", s.fluid_particles}, {"boundary", s.boundary_particles}};
    j["dp_m"] = s.dp_m;
    j["smoothing_length_m"] = s.smoothing_length_m;
    j["sound_speed_ms"] = s.sound_speed_ms;
    j["steps"] = s.steps;
    j["simulated_time_s"] = s.simulated_time_s;
    j["wall_time_s"] = s.wall_time_s;
    j["threads"] = s.threads;
    j["mass_start_kg"] = s.mass_start_kg;
    j["mass_end_kg"] = s.mass_end_kg;
    j["peak_rss_bytes"] = s.peak_rss_bytes;
    j["bodies"] = s.bodies;
    if (s.release_volume_m3) j["release_volume_m3"] = *s.release_volume_m3;
    if (!s.surges.empty()) j["surges"] = s.surges;
    if (!s.inflows.empty()) j["inflows"] = s.inflows;
    if (s.injected_mass_kg) j["injected_mass_kg"] = *s.injected_mass_kg;
    if (s.outflow_mass_kg) j["outflow_mass_kg"] = *s.outflow_mass_kg;
    if (s.outside_area_kg) j["outside_area_kg"] = *s.outside_area_kg;
    if (s.terrain) j["terrain"] = terrain_json(*s.terrain);
    j["warnings"] = s.warnings;
    j["program"] = s.program;
    j["model"] = s.model;
    j["overrides"] = s.overrides;
    j["inputs"] = s.inputs;
    j["end_reason"] = s.end_reason;
    j["at_rest"] = s.at_rest;
    j["rest_since_s"] = opt(s.rest_since_s);
    j["max_mach"] = s.max_mach;
    j["max_density_deviation"] = s.max_density_deviation;
    if (s.max_density_deviation_p99) j["max_density_deviation_p99"] = *s.max_density_deviation_p99;
    if (s.density_deviation_p99_since_s) j["density_deviation_p99_since_s"] = *s.density_deviation_p99_since_s;
    if (s.largest_density_deviation) j["largest_density_deviation"] = *s.largest_density_deviation;
    if (s.viscous_solves) j["viscous_solves"] = *s.viscous_solves;
    if (s.monitor_interval_s) {
        j["monitor_interval_s"] = *s.monitor_interval_s;
        json secs = json::array(), st = json::array();
        for (const auto& e : s.sections) secs.push_back(section_json(e));
        for (const auto& e : s.structures) st.push_back(structure_json(e));
        j["sections"] = secs;
        j["structures"] = st;
        j["max_front_velocity_ms"] = opt(s.max_front_velocity_ms);
        j["front_position_m"] = opt(s.front_position_m);
        j["runout_m"] = opt(s.runout_m);
        j["front_quantile"] = opt(s.front_quantile);
        j["mass_error"] = opt(s.mass_error);
        j["flow_path"] = points_json(s.flow_path);
        j["section_lines"] = json::object();
        for (const auto& [name, line] : s.section_lines) j["section_lines"][name] = points_json(line);
    }
    if (s.maps)
        j["maps"] = {{"files", s.maps->files},
                     {"crs", s.maps->crs},
                     {"cell_m", s.maps->cell_m},
                     {"inundation_depth_m", s.maps->inundation_depth_m}};
    if (s.inundated_area_m2) j["inundated_area_m2"] = *s.inundated_area_m2;
    if (s.intensity_area)
        j["intensity_area_m2"] = {{"low", s.intensity_area->low_m2},
                                  {"medium", s.intensity_area->medium_m2},
                                  {"high", s.intensity_area->high_m2}};
    if (s.deposit_volume_m3) j["deposit_volume_m3"] = *s.deposit_volume_m3;
    if (s.max_deposit_depth_m) j["max_deposit_depth_m"] = *s.max_deposit_depth_m;
    if (s.protected_zone)
        j["protected_zone"] = {{"name", s.protected_zone->name},
                               {"inundated_area_m2", s.protected_zone->inundated_area_m2},
                               {"polygon", points_json(s.protected_zone->polygon)}};
}

void from_json(const json& j, RunSummary& s) {
    s = RunSummary{};
    get(j, "case", s.case_name);
    get(j, "case_file", s.case_file);
    get(j, "status", s.status);
    get_opt(j, "error", s.error);
    if (j.contains("particles")) {
        get(j["particles"], "fluid", s.fluid_particles);
        get(j["particles"], "boundary", s.boundary_particles);
    }
    get(j, "dp_m", s.dp_m);
    get(j, "smoothing_length_m", s.smoothing_length_m);
    get(j, "sound_speed_ms", s.sound_speed_ms);
    get(j, "steps", s.steps);
    get(j, "simulated_time_s", s.simulated_time_s);
    get(j, "wall_time_s", s.wall_time_s);
    get(j, "threads", s.threads);
    get(j, "mass_start_kg", s.mass_start_kg);
    get(j, "mass_end_kg", s.mass_end_kg);
    get(j, "peak_rss_bytes", s.peak_rss_bytes);
    get(j, "bodies", s.bodies);
    get_opt(j, "release_volume_m3", s.release_volume_m3);
    if (j.contains("surges")) s.surges = j["surges"].get<std::vector<SurgeSummary>>();
    if (j.contains("inflows")) s.inflows = j["inflows"].get<std::vector<InflowSummary>>();
    get_opt(j, "injected_mass_kg", s.injected_mass_kg);
    get_opt(j, "outflow_mass_kg", s.outflow_mass_kg);
    get_opt(j, "outside_area_kg", s.outside_area_kg);
    if (j.contains("terrain") && j["terrain"].is_object()) s.terrain = terrain_of(j["terrain"]);
    get(j, "warnings", s.warnings);
    get(j, "program", s.program);
    get(j, "model", s.model);
    get(j, "overrides", s.overrides);
    get(j, "inputs", s.inputs);
    get(j, "end_reason", s.end_reason);
    get(j, "at_rest", s.at_rest);
    get_opt(j, "rest_since_s", s.rest_since_s);
    get(j, "max_mach", s.max_mach);
    get(j, "max_density_deviation", s.max_density_deviation);
    get_opt(j, "max_density_deviation_p99", s.max_density_deviation_p99);
    get_opt(j, "density_deviation_p99_since_s", s.density_deviation_p99_since_s);
    if (j.contains("largest_density_deviation") && j["largest_density_deviation"].is_object())
        s.largest_density_deviation = j["largest_density_deviation"].get<DensityExtreme>();
    if (j.contains("viscous_solves") && j["viscous_solves"].is_object()) s.viscous_solves = j["viscous_solves"].get<ViscousSolveSummary>();
    get_opt(j, "monitor_interval_s", s.monitor_interval_s);
    if (j.contains("sections"))
        for (const auto& e : j["sections"]) s.sections.push_back(section_of(e));
    if (j.contains("structures"))
        for (const auto& e : j["structures"]) s.structures.push_back(structure_of(e));
    get_opt(j, "max_front_velocity_ms", s.max_front_velocity_ms);
    get_opt(j, "front_position_m", s.front_position_m);
    get_opt(j, "runout_m", s.runout_m);
    get_opt(j, "front_quantile", s.front_quantile);
    get_opt(j, "mass_error", s.mass_error);
    if (j.contains("flow_path")) s.flow_path = points_of(j["flow_path"]);
    if (j.contains("section_lines"))
        for (const auto& [name, line] : j["section_lines"].items()) s.section_lines.emplace_back(name, points_of(line));
    if (j.contains("maps") && j["maps"].is_object()) {
        MapsSummary m;
        get(j["maps"], "files", m.files);
        get(j["maps"], "crs", m.crs);
        get(j["maps"], "cell_m", m.cell_m);
        get(j["maps"], "inundation_depth_m", m.inundation_depth_m);
        s.maps = m;
    }
    get_opt(j, "inundated_area_m2", s.inundated_area_m2);
    if (j.contains("intensity_area_m2") && j["intensity_area_m2"].is_object()) {
        IntensityAreas a;
        get(j["intensity_area_m2"], "low", a.low_m2);
        get(j["intensity_area_m2"], "medium", a.medium_m2);
        get(j["intensity_area_m2"], "high", a.high_m2);
        s.intensity_area = a;
    }
    get_opt(j, "deposit_volume_m3", s.deposit_volume_m3);
    get_opt(j, "max_deposit_depth_m", s.max_deposit_depth_m);
    if (j.contains("protected_zone") && j["protected_zone"].is_object()) {
        ProtectedZoneSummary z;
        get(j["protected_zone"], "name", z.name);
        get(j["protected_zone"], "inundated_area_m2", z.inundated_area_m2);
        if (j["protected_zone"].contains("polygon")) z.polygon = points_of(j["protected_zone"]["polygon"]);
        s.protected_zone = z;
    }
}

void write_run_summary(const std::string& path, const RunSummary& s) {
    write_file_atomic(path, json(s).dump(2) + "\n");
}

RunSummary read_run_summary(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the run summary");
    json j;
    try {
        j = json::parse(in);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": not a run summary (malformed JSON: " + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("status"))
        throw std::runtime_error(path + ": not a run summary (no status)");
    const json& st = j["status"];
    if (!st.is_string() || (st != "completed" && st != "interrupted" && st != "unstable"))
        throw std::runtime_error(path + ": not a run summary: key 'status': expected \"completed\", \"interrupted\" or \"unstable\", got " +
                                 st.dump());
    try {
        return j.get<RunSummary>();
    } catch (const std::exception& e) {  // a value of another type: the file was edited or is another program's
        throw std::runtime_error(path + ": not a run summary this program can read: " + e.what() +
                                 " (edited by hand, or written by another program; run the case again)");
    }
}

}  // namespace debrisflow
