#include "debrisflow/reporting/report.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <optional>
#include <functional>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/compressibility_limits.hpp"
#include "debrisflow/reporting/plot.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/vector_io.hpp"

namespace debrisflow {

namespace fs = std::filesystem;

Series read_series_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the series file");
    Series s;
    s.name = fs::path(path).stem().string();
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": empty series file");
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) s.columns.push_back(c);
    for (std::size_t no = 2; std::getline(in, line); ++no) {
        if (line.empty()) continue;
        std::vector<double> row;
        std::stringstream r(line);
        for (std::string c; std::getline(r, c, ',');) row.push_back(std::strtod(c.c_str(), nullptr));
        if (row.size() != s.columns.size())  // a run writes whole rows (atomically): this file was cut or edited
            throw std::runtime_error(path + ": line " + std::to_string(no) + " has " + std::to_string(row.size()) + " of the " +
                                     std::to_string(s.columns.size()) +
                                     " columns of its header: the file is truncated or damaged; run the case again");
        s.rows.push_back(row);
    }
    return s;
}

std::string base64_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot read");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const unsigned a = static_cast<unsigned char>(bytes[i]);
        const unsigned b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
        const unsigned c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
        const unsigned v = (a << 16) | (b << 8) | c;
        out += tbl[(v >> 18) & 63];
        out += tbl[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? tbl[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? tbl[v & 63] : '=';
    }
    return out;
}

namespace {

std::string html_escape(const std::string& s) {
    std::string o;
    for (char ch : s) {
        if (ch == '<') o += "&lt;";
        else if (ch == '>') o += "&gt;";
        else if (ch == '&') o += "&amp;";
        else o += ch;
    }
    return o;
}

std::string num(double d, int prec = 3) {
    if (!std::isfinite(d)) return "&ndash;";
    std::ostringstream s;
    // fixed notation up to 1e9 (the tables' units keep figures there: kN, kPa, m3), three
    // significant digits in scientific notation only for the tiny
    if (d != 0 && (std::abs(d) >= 1e9 || std::abs(d) < 1e-3)) s << std::scientific << std::setprecision(prec) << d;
    else s << std::fixed << std::setprecision(std::abs(d) >= 100 ? 0 : prec) << d;
    return s.str();
}
std::string num(const std::optional<double>& v, int prec = 3) { return v ? num(*v, prec) : "&ndash;"; }
std::string num(std::size_t v) { return std::to_string(v); }

// A run's 99th percentile of |rho/rho0 - 1| as `fmt` writes it, or why it is missing or partial.
template <class Fmt>
std::string density_p99(const RunSummary& j, Fmt fmt) {
    if (!j.max_density_deviation_p99) return "not recorded (a summary of before 2026-12-24)";
    std::string s = fmt(*j.max_density_deviation_p99);
    if (j.density_deviation_p99_since_s)
        s += " (from t = " + num(*j.density_deviation_p99_since_s, 1) + " s: resumed from a checkpoint that did not keep it)";
    return s;
}

double robust_max(const Raster& r, double q = 0.99) {
    std::vector<double> v;
    for (double z : r.z)
        if (std::isfinite(z) && z > 0) v.push_back(z);
    if (v.empty()) return 1.0;
    std::sort(v.begin(), v.end());
    const double m = v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1)))];
    return m > 0 ? m : 1.0;
}

Polyline points_of(const std::vector<MapPoint>& a) {
    Polyline l;
    for (const auto& p : a) l.push_back({p[0], p[1]});
    return l;
}

// The backdrop of a run's maps: the hillshade of its edited terrain and the outlines drawn over
// every map (inundation, structures, release, sections, protected zone).
struct MapBackdrop {
    Raster relief;
    std::vector<MapOverlay> overlays;
    std::array<double, 4> extent{};
};

// How the intensity classes are drawn (the run report and the matrix report).
MapPicture intensity_style() {
    MapPicture m;
    m.hide_below = 0.5;
    m.ramp = colour_ramp("classes");
    m.unit = "intensity";
    m.classes = {"low", "medium", "high"};
    return m;
}

MapBackdrop map_backdrop(const fs::path& dir, const RunSummary& j) {
    MapBackdrop bd;
    const Raster dem = read_dem((dir / kTerrainEditedFile).string());
    bd.relief = hillshade(dem);
    const Raster depth = read_dem((dir / map_file_path("deposit_depth")).string());
    bd.extent = {depth.xmin(), depth.ymin(), depth.xmax(), depth.ymax()};
    MapOverlay inund;
    for (const auto& f : read_features((dir / kInundationPolygons).string(), dem.crs_wkt))
        for (const auto& p : f.polygons) inund.polygons.push_back(p);
    inund.colour = {0.0, 0.0, 0.55};
    inund.width = 1.6;
    inund.legend = "inundated (h > " + num(j.maps ? j.maps->inundation_depth_m : 0.0, 2) + " m)";
    MapOverlay structs;
    structs.colour = {0.1, 0.1, 0.1};
    structs.width = 2.0;
    structs.fill = true;
    structs.legend = "structures";
    MapOverlay release;
    release.colour = {0.55, 0.27, 0.07};
    release.dashed = true;
    release.legend = "release area";
    if (fs::exists(dir / kStructuresFile))
        for (const auto& f : read_features((dir / kStructuresFile).string(), dem.crs_wkt)) {
            const std::string n = f.attribute("name");
            for (const auto& p : f.polygons) {
                if (n == "release") {
                    release.polygons.push_back(p);
                    continue;
                }
                structs.polygons.push_back(p);
                const auto b = p.bbox();
                structs.labels.push_back({{0.5 * (b[0] + b[2]), b[3] + 6}, n});
            }
        }
    MapOverlay secs;
    secs.colour = {0.75, 0.0, 0.55};
    secs.width = 2.0;
    secs.legend = "cross sections";
    for (const auto& [name, line] : j.section_lines) {
            const Polyline l = points_of(line);
            secs.lines.push_back(l);
            if (!l.empty()) secs.labels.push_back({{l.front().x, l.front().y - 9}, name});
        }
    MapOverlay zone;
    zone.colour = {0.85, 0.0, 0.0};
    zone.dashed = true;
    zone.width = 2.0;
    if (j.protected_zone && !j.protected_zone->polygon.empty()) {
        Polygon p;
        p.outer = points_of(j.protected_zone->polygon);
        zone.polygons.push_back(p);
        zone.legend = j.protected_zone->name;
    }
    bd.overlays = {inund, structs, release, secs, zone};
    return bd;
}

std::string html_head(const std::string& title) {
    return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escape(title) +
           "</title>\n<style>body{font-family:'DejaVu Sans',Arial,sans-serif;margin:24px auto;max-width:1150px;color:#222}"
           "h1{font-size:24px}h2{font-size:19px;margin-top:30px;border-bottom:1px solid #ccc}"
           "table{border-collapse:collapse;margin:8px 0;font-size:13px}td,th{border:1px solid #bbb;padding:4px 8px;"
           "text-align:right}th{background:#eef}td:first-child,th:first-child{text-align:left}figure{margin:18px 0}"
           "img{max-width:100%;box-sizing:border-box;border:1px solid #ddd}figcaption{font-size:13px;color:#555}"
           ".grid{display:grid;grid-template-columns:1fr 1fr;gap:10px}.warn{color:#a00}"
           // printed: A4 landscape, the tables and figures kept whole and within the page
           "@page{size:A4 landscape;margin:12mm}@media print{body{max-width:none;margin:0}"
           "table,figure{break-inside:avoid}h2{break-after:avoid}}"
           "table{max-width:100%}th{white-space:normal}.wide{font-size:11px}.wide td,.wide th{padding:3px 4px}"
           "</style></head><body>\n";
}

std::string img_tag(const fs::path& png, const std::string& rel) {
    return "<img src=\"data:image/png;base64," + base64_file(png.string()) + "\" alt=\"" + rel + "\">";
}

// A figure of the report: its file and caption.
struct Figure {
    std::string file, caption;
};

}  // namespace

std::string write_run_report(const std::string& run_dir) {
    const fs::path dir(run_dir);
    const RunSummary j = read_run_summary((dir / kSummaryFile).string());
    const fs::path out = dir / "report";
    fs::create_directories(out);
    std::vector<Figure> figs;
    auto exists = [&](const std::string& rel) { return fs::exists(dir / rel); };

    // maps
    if (j.maps && exists(kTerrainEditedFile)) {
        const MapBackdrop bd = map_backdrop(dir, j);
        const Raster& relief = bd.relief;
        const auto& overlays = bd.overlays;
        const auto& extent = bd.extent;
        auto map = [&](const std::string& name) { return read_dem((dir / map_file_path(name)).string()); };
        const Raster depth = map("deposit_depth");
        auto picture = [&](const std::string& file, const std::string& title, const Raster& values,
                           const std::string& ramp, const std::string& unit, double hide, const std::vector<MapOverlay>& ov,
                           const std::string& caption, double vmin = 0.0, double vmax = -1.0) {
            MapPicture m;
            m.title = title;
            m.relief = &relief;
            m.values = &values;
            m.hide_below = hide;
            m.vmin = vmin;
            m.vmax = vmax > vmin ? vmax : robust_max(values);
            m.ramp = colour_ramp(ramp);
            m.unit = unit;
            m.overlays = ov;
            m.extent = extent;
            render_map((out / file).string(), m);
            figs.push_back({file, caption});
        };
        const double thr = j.maps->inundation_depth_m;
        picture("map_deposit_depth.png", "Final deposit depth", depth, "depth", "depth [m]", 0.01, overlays,
                "Deposit depth at the end of the run over the hillshaded terrain (as edited by the structures), with the "
                "inundation outline (maximum flow depth above the threshold), the structures, the release area, the "
                "cross sections and the protected zone.");
        picture("map_max_depth.png", "Maximum flow depth", map("max_depth"), "depth", "depth [m]", thr, overlays,
                "Maximum flow depth over the run.");
        picture("map_max_velocity.png", "Maximum flow velocity", map("max_velocity"), "velocity", "velocity [m/s]", 0.0,
                overlays, "Maximum depth-averaged flow velocity over the run (cells ever reached by debris).");
        picture("map_max_pressure.png", "Maximum impact pressure (rho v^2)", map("max_pressure"), "pressure",
                "pressure [Pa]", 0.0, overlays, "Maximum dynamic impact pressure rho v^2 over the run.");
        const Raster cls = map("intensity");
        MapPicture m = intensity_style();
        m.title = "Intensity classes";
        m.relief = &relief;
        m.values = &cls;
        m.overlays = overlays;
        m.extent = extent;
        render_map((out / "map_intensity.png").string(), m);
        figs.push_back({"map_intensity.png", "Intensity classes from the maximum flow depth h and the maximum v h "
                                             "(rule in summary.json / docs/case-file.md)."});
        const Raster arr = map("arrival_time");
        double tmax = 0;
        for (double v : arr.z)
            if (std::isfinite(v)) tmax = std::max(tmax, v);
        picture("map_arrival_time.png", "Arrival time", arr, "time", "time [s]", -1.0, overlays,
                "Time at which the flow depth first exceeds the inundation threshold.", 0.0, std::max(tmax, 1e-6));
    }

    // charts
    auto chart = [&](const std::string& file, const std::string& title, const std::string& xl, const std::string& yl,
                     std::vector<Curve> curves, const std::string& caption) {
        if (curves.empty()) return;
        render_chart((out / file).string(), {title, xl, yl, std::move(curves)});
        figs.push_back({file, caption});
    };
    auto curves_of = [&](const Series& s, const std::string& suffix, const std::string& strip) {
        std::vector<Curve> cv;
        const auto t = s.column(0);
        for (std::size_t k = 1; k < s.columns.size(); ++k) {
            const std::string& c = s.columns[k];
            if (c.size() < suffix.size() || c.compare(c.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
            std::string lbl = c.substr(0, c.size() - suffix.size());
            if (!strip.empty() && lbl.size() > strip.size() && lbl.compare(lbl.size() - strip.size(), strip.size(), strip) == 0)
                lbl = lbl.substr(0, lbl.size() - strip.size());
            cv.push_back({lbl, t, s.column(k)});
        }
        return cv;
    };
    if (exists(series_file("sections"))) {
        const Series s = read_series_csv((dir / series_file("sections")).string());
        chart("hydrographs.png", "Hydrographs", "time [s]", "discharge Q [m3/s]", curves_of(s, "_Q_m3s", ""),
              "Discharge through each cross section (particle volume crossing per sampling interval, positive "
              "downstream).");
    }
    if (exists(series_file("structures"))) {
        const Series s = read_series_csv((dir / series_file("structures")).string());
        chart("structure_force.png", "Force normal to the face", "time [s]", "force F_n [N]", curves_of(s, "_Fn_N", ""),
              "Force of the debris on each structure along its face normal (mean over each sampling interval).");
        auto pc = curves_of(s, "_mean_pressure_Pa", "");
        for (auto& c : curves_of(s, "_pressure_Pa", "")) {
            if (c.label.size() > 5 && c.label.compare(c.label.size() - 5, 5, "_mean") == 0) continue;
            c.dashed = true;
            pc.push_back(c);
        }
        chart("structure_pressure.png", "Pressure on the structures", "time [s]", "pressure [Pa]", pc,
              "Mean pressure F_n / wetted face area per structure (solid) and the pressure at the monitoring points "
              "(dashed).");
    }
    if (exists(series_file("front"))) {
        const Series s = read_series_csv((dir / series_file("front")).string());
        chart("front_position.png", "Flow front", "time [s]", "front position along the flow path [m]",
              {{"front", s.column(0), s.column(1)}}, "Position of the flow front along the flow path.");
        chart("front_velocity.png", "Front velocity", "time [s]", "front velocity [m/s]",
              {{"front velocity", s.column(0), s.column(2)}}, "Velocity of the flow front.");
    }
    if (exists(series_file("balance"))) {
        const Series s = read_series_csv((dir / series_file("balance")).string());
        chart("energy.png", "Energy balance", "time [s]", "energy [J]",
              {{"kinetic", s.column(0), s.column(4)}, {"dissipated", s.column(0), s.column(6)}},
              "Kinetic energy of the debris and the energy dissipated since the start (initial kinetic + potential "
              "minus current).");
    }

    // HTML
    std::ostringstream h;
    h << html_head("debrisflow report: " + j.case_name);
    std::time_t now = std::time(nullptr);
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    h << "<h1>debrisflow report: " << html_escape(j.case_name) << "</h1>\n<p>Status <b>" << html_escape(j.status)
      << "</b>, case file " << html_escape(j.case_file) << ", report written " << when << ".</p>\n";
    auto row = [&](const std::string& k, const std::string& v) { h << "<tr><td>" << k << "</td><td>" << v << "</td></tr>"; };
    // what the figures rest on: the program, the model as run, the overrides, the warnings
    h << "<h2>Inputs</h2><table>";
    row("program", html_escape(j.program.empty() ? std::string("debrisflow") : j.program));
    row("case file", html_escape(j.case_file));
    row("overrides (--set)", j.overrides.empty() ? std::string("none") : html_escape([&] {
        std::string o;
        for (const auto& s : j.overrides) o += (o.empty() ? "" : ", ") + s;
        return o;
    }()));
    for (const auto& line : j.model) {
        const auto eq = line.find(" = ");
        row(html_escape(line.substr(0, eq)), html_escape(eq == std::string::npos ? std::string() : line.substr(eq + 3)));
    }
    row("smoothing length h [m]", num(j.smoothing_length_m));
    if (j.terrain) {
        row("CRS of the map coordinates", html_escape(j.terrain->crs));
        row("simulation origin in map coordinates (x, y, z) [m]",
            num(j.terrain->origin_m[0], 1) + ", " + num(j.terrain->origin_m[1], 1) + ", " + num(j.terrain->origin_m[2], 1));
    }
    h << "</table>\n";
    h << "<h2>Warnings</h2>";
    if (j.warnings.empty()) h << "<p>None.</p>\n";
    else {
        h << "<ul>";
        for (const auto& w : j.warnings) h << "<li class=\"warn\">" << html_escape(w) << "</li>";
        h << "</ul>\n";
    }
    h << "<h2>Run</h2><table>";
    if (j.terrain) row("DEM and CRS", html_escape(j.terrain->dem + ", " + j.terrain->crs));
    row("particles (fluid / boundary)", num(j.fluid_particles) + " / " + num(j.boundary_particles));
    row("particle spacing dp [m]", num(j.dp_m));
    row("simulated time [s]", num(j.simulated_time_s));
    row("steps", num(j.steps));
    row("wall time [s]", num(j.wall_time_s, 1));
    row("mass error (fluid + outflow vs start)", num(j.mass_error, 2));
    row("largest Mach number |u| / Cs (weakly compressible: <= 0.1)", num(j.max_mach, 3));
    {
        std::string where = num(j.max_density_deviation, 3);
        if (j.largest_density_deviation) {
            const DensityExtreme& e = *j.largest_density_deviation;
            std::ostringstream at;
            at << std::fixed << std::setprecision(1) << (e.deviation > 0 ? " (compressed" : " (expanded") << ", at t = " << e.t_s
               << " s at " << e.where[0] << ", " << e.where[1] << ", " << e.where[2] << ")";
            where += at.str();
        }
        row("largest density deviation |rho / rho0 - 1|", where);
    }
    row("99% of the debris within |rho / rho0 - 1| (largest over the steps)", density_p99(j, [](double v) { return num(v, 3); }));
    if (j.release_volume_m3) row("release volume [m3]", num(j.release_volume_m3));
    h << "</table>\n";
    h << "<h2>Key figures</h2><table>";
    for (const auto& [v, label] : std::vector<std::pair<std::optional<double>, std::string>>{
             {j.inundated_area_m2, "inundated area [m2]"},
             {j.deposit_volume_m3, "deposit volume in the area [m3]"},
             {j.max_deposit_depth_m, "maximum deposit depth [m]"},
             {j.max_front_velocity_ms, "maximum front velocity [m/s]"},
             {j.runout_m, "run-out of the front along the flow path [m]"},
             {j.outflow_mass_kg ? std::optional<double>(*j.outflow_mass_kg + j.outside_area_kg.value_or(0.0)) : std::nullopt,
              "mass that left the area [kg] (removed, and beyond its edge at the end)"}})
        if (v) row(label, num(v));
    if (j.protected_zone)
        row("inundated area of " + html_escape(j.protected_zone->name) + " [m2]", num(j.protected_zone->inundated_area_m2));
    if (j.intensity_area) {
        row("area of intensity high [m2]", num(j.intensity_area->high_m2));
        row("area of intensity medium [m2]", num(j.intensity_area->medium_m2));
        row("area of intensity low [m2]", num(j.intensity_area->low_m2));
    }
    h << "</table>\n";
    if (!j.sections.empty()) {
        h << "<h2>Cross sections</h2><table><tr><th>section</th><th>peak discharge Qm [m3/s]</th><th>time of peak [s]</th>"
             "<th>Qm filtered [m3/s] (window [s])</th><th>arrival t0 [s]</th><th>volume passed [m3]</th><th>largest flow depth [m]</th>"
             "<th>largest mean velocity [m/s]</th><th>particles through the depth</th></tr>";
        for (const auto& s : j.sections)
            h << "<tr><td>" << html_escape(s.name) << "</td><td>" << num(s.peak_discharge_m3s) << "</td><td>"
              << (s.peak_discharge_m3s > 0 ? num(s.time_of_peak_s) : std::string("&ndash;")) << "</td><td>"
              << num(s.filtered_peak_discharge_m3s) << " ("
              << num(s.discharge_window_s) << ")</td><td>" << num(s.arrival_time_s) << "</td><td>" << num(s.volume_m3)
              << "</td><td>" << num(s.max_flow_depth_m) << "</td><td>" << num(s.max_velocity_ms) << "</td><td>"
              << num(j.dp_m > 0 ? s.max_flow_depth_m / j.dp_m : 0.0) << "</td></tr>";
        h << "</table>\n";
    }
    if (!j.surges.empty()) {
        h << "<h2>Surges</h2><table><tr><th>release</th><th>start [s]</th><th>particles</th><th>requested volume [m3]</th>"
             "<th>realised volume [m3]</th><th>started in the run</th></tr>";
        for (const SurgeSummary& g : j.surges)
            h << "<tr><td>" << html_escape(g.name) << "</td><td>" << num(g.start_s) << "</td><td>" << g.particles << "</td><td>"
              << num(g.requested_volume_m3) << "</td><td>" << num(g.volume_m3) << "</td><td>" << (g.started ? "yes" : "no")
              << "</td></tr>";
        h << "</table>\n";
    }
    if (!j.structures.empty()) {
        h << "<h2>Structures</h2><table><tr><th>structure</th><th>type</th><th>peak force [kN]</th><th>peak mean pressure "
             "[kPa]</th><th>time of peak force [s]</th><th>retained volume [m3]</th></tr>";
        for (const auto& s : j.structures) {
            h << "<tr><td>" << html_escape(s.name) << "</td><td>" << html_escape(s.type) << "</td><td>"
              << num(kilo(s.peak_force_N)) << "</td><td>" << num(kilo(s.peak_pressure_Pa)) << "</td><td>" << num(s.time_of_peak_s)
              << "</td><td>" << num(s.retained_volume_m3) << "</td></tr>";
            for (const auto& p : s.pressure_points)
                h << "<tr><td>&nbsp;&nbsp;point " << html_escape(p.name) << "</td><td></td><td></td><td>"
                  << num(p.peak_pressure_Pa / 1e3) << "</td><td>" << num(p.time_of_peak_s) << "</td><td></td></tr>";
        }
        h << "</table>\n";
        const bool sensors = std::any_of(j.structures.begin(), j.structures.end(), [](const StructureSummary& s) {
            return std::any_of(s.pressure_points.begin(), s.pressure_points.end(),
                               [](const PressurePointSummary& p) { return p.area_m2.has_value(); });
        });
        if (sensors) {
            h << "<h2>Pressure sensors</h2><p>The mean pressure over the face particles within a disc of the sensor's "
                 "area (the area they cover is given: a sensor smaller than one particle's face reads one particle); "
                 "its peak as sampled and filtered with the load-cell window.</p><table><tr><th>structure</th>"
                 "<th>sensor</th><th>area [m2]</th><th>covered [m2]</th><th>peak [kPa]</th><th>filtered peak [kPa]</th>"
                 "<th>at [s]</th></tr>";
            for (const auto& s : j.structures)
                for (const auto& p : s.pressure_points)
                    if (p.area_m2)
                        h << "<tr><td>" << html_escape(s.name) << "</td><td>" << html_escape(p.name) << "</td><td>"
                          << num(p.area_m2) << "</td><td>" << num(p.covered_area_m2) << "</td><td>"
                          << num(p.peak_pressure_Pa / 1e3) << "</td><td>" << num(kilo(p.filtered_peak_pressure_Pa))
                          << "</td><td>" << num(p.time_of_filtered_peak_s) << "</td></tr>";
            h << "</table>\n";
        }
        bool any = false;
        for (const auto& s : j.structures) any = any || s.design.has_value();
        if (any) {
            // the load-cell filtered force against the design formulas (docs/model.md "Design loads")
            h << "<h2>Design loads</h2><p>SPH: the face-normal force filtered by a centred moving average (a load "
                 "cell's response); the approaching flow (depth h, velocity v, width w) from each dam's approach "
                 "section upstream, at its largest momentum flux; face pressure = filtered force / (h w). Each "
                 "formula's force on the face h x w and the ratio SPH / formula.</p>"
                 "<table><tr><th>structure</th><th>filtered peak force [kN]</th><th>window [s]</th><th>at [s]</th>"
                 "<th>approach h [m]</th><th>v [m/s]</th><th>w [m]</th><th>face pressure [kPa]</th>"
                 "<th>formula</th><th>pressure [kPa]</th><th>force [kN]</th><th>SPH / formula</th></tr>";
            for (const auto& s : j.structures) {
                if (!s.design) continue;
                const DesignLoadSummary& d = *s.design;
                const std::size_t rows = std::max<std::size_t>(1, d.formulas.size());
                for (std::size_t k = 0; k < rows; ++k) {
                    h << "<tr>";
                    if (k == 0)
                        h << "<td rowspan=\"" << rows << "\">" << html_escape(s.name) << "</td><td rowspan=\"" << rows << "\">"
                          << num(d.filtered_peak_force_N / 1e3) << "</td><td rowspan=\"" << rows << "\">" << num(d.filter_window_s)
                          << "</td><td rowspan=\"" << rows << "\">" << num(d.time_of_filtered_peak_s) << "</td><td rowspan=\"" << rows
                          << "\">" << num(d.approach.depth_m) << "</td><td rowspan=\"" << rows << "\">" << num(d.approach.velocity_ms)
                          << "</td><td rowspan=\"" << rows << "\">" << num(d.approach.width_m) << "</td><td rowspan=\"" << rows
                          << "\">" << num(d.face_pressure_Pa / 1e3) << "</td>";
                    if (k < d.formulas.size())
                        h << "<td>" << html_escape(d.formulas[k].load.name) << "</td><td>" << num(d.formulas[k].load.pressure_Pa / 1e3)
                          << "</td><td>" << num(d.formulas[k].load.force_N / 1e3) << "</td><td>" << num(d.formulas[k].force_ratio)
                          << "</td>";
                    h << "</tr>";
                }
            }
            h << "</table>\n";
        }
    }
    h << "<h2>Pictures</h2>\n";
    for (const Figure& f : figs)
        h << "<figure>" << img_tag(out / f.file, f.file) << "<figcaption>" << html_escape(f.caption) << " (<a href=\"" << f.file << "\">" << f.file
          << "</a>)</figcaption></figure>\n";
    // the files the folder holds (a run without snapshots has no particles.pvd, a box case no maps)
    std::vector<std::string> files;
    std::string series;
    for (const char* f : {"sections.csv", "structures.csv", "front.csv", "balance.csv", kTimeSeriesFile})
        if (fs::exists(dir / f)) series += (series.empty() ? "" : ", ") + std::string(f);
    if (!series.empty()) files.push_back("series: " + series);
    if (fs::exists(dir / kHdf5File)) files.push_back(std::string("everything in ") + kHdf5File);
    if (fs::exists(dir / "maps")) files.push_back("maps (GeoTIFF, the DEM's CRS) in maps/");
    if (fs::exists(dir / kResultsGeoPackage)) files.push_back(std::string("the results for GIS in ") + kResultsGeoPackage);
    if (fs::exists(dir / kSnapshotCollection)) files.push_back(std::string("particles in ") + kSnapshotCollection + " (ParaView)");
    h << "<h2>Files</h2><p>";
    for (std::size_t k = 0; k < files.size(); ++k) h << (k ? "; " : "") << html_escape(files[k]);
    h << ".</p>\n</body></html>\n";
    const std::string html = (out / "report.html").string();
    write_file_atomic(html, h.str());
    return html;
}

std::string write_matrix_report(const std::string& out_dir, const Comparison& cmp, const Convergence* study) {
    const fs::path dir(out_dir), out = dir / "report";
    fs::create_directories(out);
    const auto& rows = cmp.rows;
    const std::vector<std::string>& sections = cmp.sections;
    const std::vector<std::string>& forced = cmp.structures;
    std::ostringstream h;
    h << html_head("debrisflow matrix: " + cmp.matrix);
    h << "<h1>Scenario matrix " << html_escape(cmp.matrix) << "</h1>\n<p>" << rows.size() << " groups ("
      << html_escape(cmp.kind) << "), baseline <b>" << html_escape(cmp.baseline) << "</b>; ranked by";
    for (const auto& k : cmp.rank_by) h << " " << html_escape(k);
    h << " (smaller first; '-' larger first). Groups whose ranked figures differ by less than the figures' "
         "resolution tie and share a rank (=";
    for (const auto& [c, tol] : cmp.tie_tolerance) h << "; " << html_escape(c) << " within " << num(tol);
    h << ").</p>\n";
    // the table: the paper's Table 4 layout (Qm, t0 per section), then loads, retention, areas
    // two tables in rank order (ties in group order), each within an A4 landscape page: the flow
    // (Qm, t0 per section, the areas) and the loads with the ranked figures' change
    std::vector<const ComparisonRow*> by_rank;
    for (const auto& r : rows) by_rank.push_back(&r);
    const auto place = [](const ComparisonRow* r) { return r->rank > 0 ? r->rank : SIZE_MAX; };  // the unranked last
    std::stable_sort(by_rank.begin(), by_rank.end(), [&](const ComparisonRow* a, const ComparisonRow* b) { return place(a) < place(b); });
    std::vector<std::string> ranked;  // the ranked columns, for their change against the baseline
    for (const auto& k : cmp.rank_by) ranked.push_back(!k.empty() && k[0] == '-' ? k.substr(1) : k);
    const auto head = [&](const ComparisonRow& r) {
        const bool tie = r.rank > 0 && std::count_if(rows.begin(), rows.end(), [&](const ComparisonRow& o) { return o.rank == r.rank; }) > 1;
        // a group that did not complete is not ranked: its status instead of a rank
        h << "<tr><td>" << (r.rank > 0 ? num(r.rank) : "not ranked: " + html_escape(r.status)) << (tie ? "=" : "") << "</td><td>" << html_escape(r.group) << "</td><td>" << html_escape(r.label) << "</td>";
    };
    h << "<h2>Comparison: the flow</h2><table class=\"wide\"><tr><th>rank</th><th>group</th><th>structures</th>";
    for (const auto& s : sections) h << "<th>Qm " << html_escape(s) << " [m3/s]</th>";
    for (const auto& s : sections) h << "<th>t0 " << html_escape(s) << " [s]</th>";
    h << "<th>inundated [m2]</th><th>protected zone inundated [m2]</th><th>run-out [m]</th></tr>\n";
    for (const ComparisonRow* r : by_rank) {
        head(*r);
        for (const auto& s : sections) h << "<td>" << num(r->value(column::peak_discharge(s))) << "</td>";
        for (const auto& s : sections) h << "<td>" << num(r->value(column::arrival_time(s)), 1) << "</td>";
        h << "<td>" << num(r->value(column::kInundatedArea)) << "</td><td>" << num(r->value(column::kProtectedZoneArea))
          << "</td><td>" << num(r->value(column::kRunout), 1) << "</td></tr>\n";
    }
    h << "</table>\n<h2>Comparison: the loads and the change against " << html_escape(cmp.baseline)
      << "</h2><table class=\"wide\"><tr><th>rank</th><th>group</th><th>structures</th>";
    for (const auto& s : forced) h << "<th>peak force " << html_escape(s) << " [kN]</th><th>peak pressure " << html_escape(s) << " [kPa]</th>";
    for (const auto& k : ranked) h << "<th>" << html_escape(k) << " vs " << html_escape(cmp.baseline) << " [%]</th>";
    h << "<th>status</th></tr>\n";
    for (const ComparisonRow* r : by_rank) {
        head(*r);
        for (const auto& s : forced)
            h << "<td>" << num(kilo(r->value(column::peak_force(s)))) << "</td><td>" << num(kilo(r->value(column::peak_pressure(s))))
              << "</td>";
        for (const auto& k : ranked) {
            const auto c = r->change_pct.find(k);
            h << "<td>" << (c != r->change_pct.end() ? num(c->second, 1) : std::string("&ndash;")) << "</td>";
        }
        h << "<td>" << html_escape(r->status) << "</td></tr>\n";
    }
    h << "</table><p>Every column, the retained volumes, intensity areas and the change of each group against the "
         "baseline are in comparison.csv and comparison.json.</p>\n";
    // what each group's figures rest on (its summary.json): how it ended and how compressed it ran
    h << "<h2>What the figures rest on</h2><table class=\"wide\"><tr><th>group</th><th>dp [m]</th><th>steps</th>"
         "<th>end</th><th>largest Mach |u| / Cs</th><th>largest |rho / rho0 - 1| (sign, t)</th>"
         "<th>99% of the debris within</th><th>warnings</th></tr>\n";
    for (const ComparisonRow* r : by_rank) {
        const fs::path f = dir / r->group / kSummaryFile;
        if (!fs::exists(f)) continue;
        const RunSummary j = read_run_summary(f.string());
        std::string end = j.end_reason == "at_rest" && j.rest_since_s ? "at rest from " + num(*j.rest_since_s, 1) + " s"
                                                                       : html_escape(j.end_reason);
        if (j.end_reason == "end_time" && !j.at_rest) end += " (still moving)";
        const auto pct = [](double v) { return num(100 * v, 2) + "%"; };
        std::string dev = pct(j.max_density_deviation);
        if (j.largest_density_deviation)
            dev += std::string(j.largest_density_deviation->deviation > 0 ? " (compressed" : " (expanded") + ", " +
                   num(j.largest_density_deviation->t_s, 1) + " s)";
        const bool mach_warn = j.max_mach > (j.loaded_structures().empty() ? kMachWarning : kLoadMachWarning);
        const bool bulk_warn = j.max_density_deviation_p99.value_or(0) > kDensityDeviationWarning;
        h << "<tr><td>" << html_escape(r->group) << "</td><td>" << num(j.dp_m, 2) << "</td><td>" << num(j.steps)
          << "</td><td>" << end << "</td><td" << (mach_warn ? " class=\"warn\"" : "") << ">" << num(j.max_mach, 2)
          << "</td><td>" << dev << "</td><td" << (bulk_warn ? " class=\"warn\"" : "") << ">"
          << density_p99(j, pct) << "</td><td>" << num(j.warnings.size()) << "</td></tr>\n";
    }
    h << "</table><p>Weakly compressible SPH wants Mach &le; 0.1 and the density within 3% of rho0; the runs warn above "
      << kMachWarning << " and " << 100 * kDensityDeviationWarning << "%, and above Mach " << kLoadMachWarning
      << " where the flow pushed on a structure: its peak forces come out low (marked "
         "red). The largest deviation can be one particle's (an impact, or the stretched edge of the flow); the 99th "
         "percentile is the bulk's. Each group's warnings are in its report and summary.json.</p>\n";
    if (study) {  // a sweep over dp: how far the two finest runs lie apart, figure by figure
        h << "<h2>Convergence with dp</h2><p>" << html_escape(study->headline())
          << (study->not_converged().empty() ? "" : "; the others have not converged at this resolution")
          << " (convergence.csv).</p><table><tr><th>figure</th>";
        for (double d : study->dp) h << "<th>dp " << num(d, 2) << " m</th>";
        h << "<th>finest vs next [%]</th><th>converged</th></tr>\n";
        for (const auto& r : study->rows) {
            if (!r.measured) continue;
            h << "<tr><td>" << html_escape(r.column) << "</td>";
            for (const auto& v : r.values) h << "<td>" << num(v) << "</td>";
            h << "<td>" << num(r.change_pct, 1) << "</td><td" << (r.converged ? ">yes" : " class=\"warn\">no") << "</td></tr>\n";
        }
        h << "</table>\n";
    }

    // hydrographs of all groups per section, force curves of all groups per structure
    // (of the completed groups only: an interrupted or failed group's folder may hold a part of
    // its series, or an earlier run's files, and a missing one nothing)
    const auto completed = [](const ComparisonRow& r) { return r.status == "completed"; };
    std::vector<Series> sec_series, st_series;
    for (const auto& r : rows) {
        const fs::path g = dir / r.group;
        if (!completed(r)) {
            sec_series.emplace_back();
            st_series.emplace_back();
            continue;
        }
        const fs::path sec = g / series_file("sections"), st = g / series_file("structures");
        sec_series.push_back(fs::exists(sec) ? read_series_csv(sec.string()) : Series{});
        st_series.push_back(fs::exists(st) ? read_series_csv(st.string()) : Series{});
    }
    auto overlay = [&](const std::vector<Series>& ser, const std::string& column) {
        std::vector<Curve> cv;
        for (std::size_t k = 0; k < rows.size(); ++k) {
            const auto& c = ser[k].columns;
            if (std::find(c.begin(), c.end(), column) == c.end()) continue;
            cv.push_back({rows[k].group + " " + rows[k].label, ser[k].column(0),
                          ser[k].column(column)});
        }
        return cv;
    };
    h << "<h2>Hydrographs</h2>\n";
    for (const auto& s : sections) {
        const std::string file = "hydrograph_" + s + ".png";
        render_chart((out / file).string(), {"Discharge at " + s + ", all groups", "time [s]", "Q [m3/s]", overlay(sec_series, s + "_Q_m3s")});
        h << "<figure>" << img_tag(out / file, file) << "<figcaption>Q(t) at " << html_escape(s) << " for every group.</figcaption></figure>\n";
    }
    h << "<h2>Loads on the structures</h2>\n";
    for (const auto& s : forced) {
        const std::string file = "force_" + s + ".png";
        render_chart((out / file).string(), {"Force normal to " + s + ", all groups", "time [s]", "F_n [N]", overlay(st_series, s + "_Fn_N")});
        h << "<figure>" << img_tag(out / file, file) << "<figcaption>Force on " << html_escape(s)
          << " along its face normal (interval means) in every group that has it.</figcaption></figure>\n";
    }
    // the groups' maps side by side, each on one scale for all groups: the deposit, its change
    // against the baseline, the intensity classes. A group's backdrop (hillshade, outlines) is
    // built once for all three.
    std::vector<std::optional<MapBackdrop>> backdrops(rows.size());
    const auto grid_of_maps = [&](const std::string& heading, const std::string& note, const std::string& prefix,
                                  const std::vector<Raster>& values, const MapPicture& style, bool against_baseline) {
        h << "<h2>" << html_escape(heading) << "</h2>" << note << "<div class=\"grid\">\n";
        for (std::size_t k = 0; k < rows.size(); ++k) {
            if (values[k].z.empty()) continue;
            const fs::path g = dir / rows[k].group;
            if (!backdrops[k]) backdrops[k] = map_backdrop(g, read_run_summary((g / kSummaryFile).string()));
            MapPicture m = style;
            m.title = rows[k].group + (against_baseline ? " minus " + cmp.baseline : ": " + rows[k].label);
            m.relief = &backdrops[k]->relief;
            m.values = &values[k];
            m.overlays = backdrops[k]->overlays;
            m.extent = backdrops[k]->extent;
            const std::string file = prefix + rows[k].group + ".png";
            render_map((out / file).string(), m, 900);
            h << "<figure>" << img_tag(out / file, file) << "<figcaption>" << html_escape(m.title) << "</figcaption></figure>\n";
        }
        h << "</div>\n";
    };
    // a raster of every group (empty where it has none) and the largest |value| (0.995 quantile)
    const auto read_all = [&](const std::function<fs::path(const ComparisonRow&)>& path, double& vmax) {
        std::vector<Raster> all;
        vmax = 0;
        for (const auto& r : rows) {
            const fs::path p = path(r);
            all.push_back(completed(r) && fs::exists(p) ? read_dem(p.string()) : Raster{});
            Raster mag = all.back();
            for (double& v : mag.z) v = std::abs(v);
            if (!mag.z.empty()) vmax = std::max(vmax, robust_max(mag, 0.995));
        }
        return all;
    };
    if (std::any_of(rows.begin(), rows.end(),
                    [&](const ComparisonRow& r) { return completed(r) && fs::exists(dir / r.group / map_file_path("deposit_depth")); })) {
        double vmax = 0;
        const auto depths = read_all([&](const ComparisonRow& r) { return dir / r.group / map_file_path("deposit_depth"); }, vmax);
        MapPicture depth;
        depth.hide_below = 0.01;
        depth.vmax = vmax > 0 ? vmax : 1.0;
        depth.ramp = colour_ramp("depth");
        depth.unit = "depth [m]";
        grid_of_maps("Deposit depth", "", "deposit_", depths, depth, false);

        const auto diffs = read_all([&](const ComparisonRow& r) {
            return dir / "differences" / (r.group + "_minus_" + cmp.baseline + "_deposit_depth.tif");
        }, vmax);
        MapPicture change;
        change.hide_below = 0.01;
        change.hide_by_magnitude = true;
        change.vmax = vmax > 0 ? vmax : 1.0;
        change.vmin = -change.vmax;
        change.ramp = colour_ramp("difference");
        change.unit = "change [m]";
        grid_of_maps("Deposit depth against " + cmp.baseline,
                     "<p>Group minus baseline: red where a group deposits more, blue less (differences/*.tif, also of the "
                     "maximum depth).</p>", "difference_", diffs, change, true);

        double unused = 0;
        const auto classes = read_all([&](const ComparisonRow& r) { return dir / r.group / map_file_path("intensity"); }, unused);
        grid_of_maps("Intensity", "", "intensity_", classes, intensity_style(), false);
    }
    h << "</body></html>\n";
    const std::string html = (out / "matrix.html").string();
    write_file_atomic(html, h.str());
    return html;
}

}  // namespace debrisflow
