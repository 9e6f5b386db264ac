#include "monitor_spec_toml.hpp"

#include <cmath>
#include <tuple>

#include <filesystem>
#include <set>

#include "debrisflow/structures/footprint.hpp"
#include "debrisflow/terrain/polygon.hpp"
#include "debrisflow/terrain/vector_io.hpp"

namespace debrisflow {

namespace {

std::string resolve(const std::string& file, const std::string& rel) {
    const std::filesystem::path p(rel);
    return p.is_absolute() ? rel : (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

// One feature of a vector layer: the one whose "name" is `name`, or the only one.
Feature feature_from(Section& s, const std::string& name, const std::string& wkt) {
    const std::string path = resolve(s.file(), s.string_or("file", "", {}));
    std::vector<Feature> fs;
    try {
        fs = read_features(path, wkt);
    } catch (const TerrainError& e) {
        s.fail("file", std::string("a readable vector layer: ") + e.what());
    }
    std::vector<const Feature*> hits;
    for (const Feature& f : fs)
        if (!name.empty() && f.attribute("name") == name) hits.push_back(&f);
    if (hits.empty() && fs.size() == 1) hits.push_back(&fs.front());
    if (hits.size() != 1)
        s.fail("file", "one feature with name = '" + name + "' in " + path + " (found " + std::to_string(hits.size()) +
                           " of " + std::to_string(fs.size()) + " features)");
    return *hits.front();
}

// The map extent a monitor must lie in: the DEM (terrain cases) or the domain (box cases).
struct Extent {
    double x0, y0, x1, y1;
    std::string what;
    bool contains(const Point2& p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
};

void check_inside(Section& s, const std::string& key, const std::vector<Point2>& pts, const Extent& e) {
    for (const Point2& p : pts)
        if (!e.contains(p))
            s.fail(key, "points inside " + e.what + " (x " + Section::fmt(e.x0) + ".." + Section::fmt(e.x1) + ", y " +
                            Section::fmt(e.y0) + ".." + Section::fmt(e.y1) + "), got (" + Section::fmt(p.x) + ", " +
                            Section::fmt(p.y) + "): check the coordinates and their CRS");
}

// How far above the highest ground along a section its z_range may begin and still meet a
// flow [m]: more than any debris flow is deep.
constexpr double kSectionBandAboveGroundM = 100.0;

// Whether a polyline has a point inside the polygons (tested every 1/64 of each segment and at
// its ends: enough for a section across a valley of an area of interest).
bool crosses_area(const Polyline& line, const std::vector<Polygon>& area) {
    for (std::size_t k = 0; k < line.size(); ++k) {
        if (contains_any(area, line[k].x, line[k].y)) return true;
        if (k + 1 == line.size()) break;
        for (int q = 1; q < 64; ++q) {
            const double f = q / 64.0;
            if (contains_any(area, line[k].x + f * (line[k + 1].x - line[k].x), line[k].y + f * (line[k + 1].y - line[k].y)))
                return true;
        }
    }
    return false;
}

// A pressure point on a check dam reads the fluid within the kernel support of it: it must lie
// within the support of the dam's face, horizontally and in height (a point 200 m off, or given
// as a height above the ground instead of an elevation, reads nothing the whole run).
void check_on_dam_face(Section& s, const TerrainScene& scene, const PressurePointSpec& p) {
    const CheckDam* dam = nullptr;
    for (const auto& d : scene.structures.dams)
        if (d.name == p.structure) dam = &d;
    const BuiltStructure* built = nullptr;
    for (const auto& b : scene.built)
        if (b.name == p.structure) built = &b;
    if (!dam || !built || dam->crest.size() < 2) return;
    const double reach = 0.5 * built->thickness_m + scene.support;
    const double off = nearest_on_polyline(dam->crest, p.point[0], p.point[1]).distance;
    if (off > reach)
        s.fail("point", "a point on the face of '" + p.structure + "' (within " + Section::fmt(reach) +
                            " m of its crest line: half its thickness and the kernel support); it lies " + Section::fmt(off) +
                            " m from it");
    const Raster::Sample g = scene.edited.sample(p.point[0], p.point[1]);
    if (g.ok && (p.point[2] < g.value - scene.support || p.point[2] > built->crest_elevation + scene.support))
        s.fail("point", "an elevation on the face of '" + p.structure + "', between the ground there (" + Section::fmt(g.value) +
                            " m) and its crest (" + Section::fmt(built->crest_elevation) + " m); got z = " + Section::fmt(p.point[2]) +
                            " m (z is an elevation in m of the DEM's datum, not a height above the ground)");
}

}  // namespace

void read_monitor_spec(const toml::table& root, const std::string& file, CaseDefinition& c) {
    MonitorSpec& m = c.monitors;
    const bool on_terrain = static_cast<bool>(c.terrain);
    const std::string wkt = on_terrain ? c.terrain->dem.crs_wkt : "";
    Extent ext;
    if (on_terrain) {
        const Raster& d = c.terrain->dem;
        ext = {d.xmin(), d.ymin(), d.xmax(), d.ymax(), "the DEM"};
    } else {
        const Domain& d = c.solver.domain;
        ext = {d.lo[0], d.lo[1], d.hi[0], d.hi[1], "[domain]"};
    }

    Section mon = section(root, "monitors", file, false);
    if (mon.has("interval") && mon.number("interval", 0.0, 1e7, "s", nullptr, true) > c.output.end_time)
        mon.fail("interval", "a sampling interval no longer than the run (output.end_time = " + Section::fmt(c.output.end_time) +
                                 " s), got " + Section::fmt(mon.number("interval", 0.0, 1e7, "s", nullptr, true)) + " s");
    m.interval_s = mon.number_or("interval", 0.0, 0.0, c.output.end_time, "s", true);
    if (!mon.has("interval")) m.interval_s = 0.0;
    if (mon.has("flow_path")) {
        m.flow_path = mon.points("flow_path", 2);
        check_inside(mon, "flow_path", m.flow_path, ext);
        double length = 0;
        for (std::size_t k = 1; k < m.flow_path.size(); ++k)
            length += std::hypot(m.flow_path[k].x - m.flow_path[k - 1].x, m.flow_path[k].y - m.flow_path[k - 1].y);
        if (!(length > 0)) mon.fail("flow_path", "a path of some length (at least two distinct points), got one of length 0");
    }
    m.front_quantile = mon.number_or("front_quantile", 0.99, 0.5, 1.0, "");
    m.discharge_window_s = mon.number_or("discharge_window", 1.0, 0.0, 1e6, "s");
    if (mon.has("protected_zone") && mon.has("protected_zone_file"))
        mon.fail("protected_zone", "either protected_zone or protected_zone_file, not both");
    m.protected_zone_name = mon.string_or("protected_zone_name", "protected zone", {});
    if (mon.has("protected_zone")) {
        Polygon p;
        p.outer = mon.points("protected_zone", 3);
        check_inside(mon, "protected_zone", p.outer, ext);
        if (!(p.area() > 0)) mon.fail("protected_zone", "a polygon with an area (at least three points not on one line), got one of area 0");
        m.protected_zone = p;
    } else if (mon.has("protected_zone_file")) {
        const std::string path = resolve(file, mon.string_or("protected_zone_file", "", {}));
        std::vector<Feature> fs;
        try {
            fs = read_features(path, wkt);
        } catch (const TerrainError& e) {
            mon.fail("protected_zone_file", std::string("a readable polygon layer: ") + e.what());
        }
        if (fs.empty() || fs.front().polygons.empty())
            mon.fail("protected_zone_file", "a layer whose first feature is a polygon (" + path + ")");
        m.protected_zone = fs.front().polygons.front();
        if (!(m.protected_zone->area() > 0))
            mon.fail("protected_zone_file", "a polygon with an area, got one of area 0 (" + path + ")");
        if (fs.front().attribute("name") != "" && !mon.has("protected_zone_name"))
            m.protected_zone_name = fs.front().attribute("name");
    }
    mon.reject_unknown();

    std::set<std::string> names;
    int k = 0;
    for (const toml::table* t : array_of_tables(root, "section", file)) {
        Section s(t, "section[" + std::to_string(k++) + "]", file);
        SectionSpec sec;
        sec.name = s.name_or("name", "");
        if (!names.insert(sec.name).second) s.fail("name", "a name not used by another section, got \"" + sec.name + "\"");
        if (s.has("line") && s.has("file")) s.fail("line", "either line or file, not both");
        if (s.has("file")) {
            const Feature f = feature_from(s, sec.name, wkt);
            if (f.lines.empty()) s.fail("file", "a line feature named '" + sec.name + "'");
            sec.line = f.lines.front();
        } else {
            sec.line = s.points("line", 2);
        }
        check_inside(s, s.has("file") ? "file" : "line", sec.line, ext);
        double length = 0;
        for (std::size_t q = 1; q < sec.line.size(); ++q)
            length += std::hypot(sec.line[q].x - sec.line[q - 1].x, sec.line[q].y - sec.line[q - 1].y);
        if (!(length > 0))  // (it counted nothing, every figure 0)
            s.fail(s.has("file") ? "file" : "line", "a section line of some length (at least two distinct points), got one of length 0");
        if (on_terrain)  // a check dam's approach section is named after it (monitors.cpp)
            for (const auto& b : c.terrain->built)
                if (b.type == "check_dam" && sec.name == b.name + "_approach")
                    s.fail("name", "a name other than '" + sec.name + "', which names check dam '" + b.name +
                                       "''s own approach section (its design figures)");
        if (on_terrain && !crosses_area(sec.line, c.terrain->aoi))
            s.fail(s.has("file") ? "file" : "line",
                   "a section line that reaches into the area of interest (the flow is simulated only there); '" + sec.name +
                       "' lies wholly outside it");
        if (s.has("z_range")) {
            const toml::node* n = s.node("z_range");
            const toml::array* a = n->as_array();
            auto num = [&](std::size_t i) -> double {
                const toml::node* e = a && a->size() == 2 ? a->get(i) : nullptr;
                if (e && e->value<double>()) return *e->value<double>();
                s.fail("z_range", "[z_min, z_max] in m (elevations)");
            };
            sec.z_min = num(0);
            sec.z_max = num(1);
            if (!(sec.z_max > sec.z_min)) s.fail("z_range", "z_max > z_min");
            if (on_terrain) {  // the band must meet the flow: from below the highest ground to above the lowest
                double lo = 1e300, hi = -1e300;
                for (std::size_t k = 0; k + 1 < sec.line.size(); ++k)
                    for (int q = 0; q <= 64; ++q) {
                        const double f = q / 64.0;
                        const Raster::Sample g = c.terrain->dem.sample(sec.line[k].x + f * (sec.line[k + 1].x - sec.line[k].x),
                                                                       sec.line[k].y + f * (sec.line[k + 1].y - sec.line[k].y));
                        if (g.ok) lo = std::min(lo, g.value), hi = std::max(hi, g.value);
                    }
                if (lo <= hi && (sec.z_max < lo || sec.z_min > hi + kSectionBandAboveGroundM))
                    s.fail("z_range", "a band of elevations [m] that meets the flow; [" + Section::fmt(sec.z_min) + ", " +
                                          Section::fmt(sec.z_max) + "] lies " + (sec.z_max < lo ? "below" : "far above") +
                                          " the ground along the section (" + Section::fmt(lo) + " to " + Section::fmt(hi) +
                                          " m; z_range is in the DEM's elevations, not heights above the ground)");
            }
        }
        if (s.has("threshold")) sec.threshold_m3s = s.number("threshold", 0.0, kInf, "m3/s");
        s.reject_unknown();
        m.sections.push_back(sec);
    }

    for (const auto& f : m.faces)
        if (!f.approach_section.empty() && !names.count(f.approach_section))
            throw CaseError(file + ": wall '" + f.body + "': key 'approach_section': expected the name of a [[section]] of this case, got \"" +
                            f.approach_section + "\"");

    // the structures a pressure point may sit on: dams and walls
    std::set<std::string> solid;
    if (on_terrain)
        for (const auto& b : c.terrain->built)
            if (b.type == "check_dam") solid.insert(b.name);
    for (const auto& f : m.faces) solid.insert(f.body);
    k = 0;
    std::set<std::string> point_names;
    for (const toml::table* t : array_of_tables(root, "pressure_point", file)) {
        Section s(t, "pressure_point[" + std::to_string(k) + "]", file);
        PressurePointSpec p;
        std::vector<std::string> allowed(solid.begin(), solid.end());
        if (allowed.empty()) s.fail("structure", "a check dam or a wall with face_normal (none in this case)");
        p.structure = s.string_or("structure", "", allowed);
        p.name = s.name_or("name", "P" + std::to_string(k + 1));
        if (!point_names.insert(p.name).second) s.fail("name", "a name of its own: '" + p.name + "' names another pressure point");
        p.point = s.vec3("point", nullptr, "m");
        check_inside(s, "point", {{p.point[0], p.point[1]}}, ext);
        if (on_terrain) check_on_dam_face(s, *c.terrain, p);
        p.area_m2 = s.number_or("area", 0.0, 0.0, 1e4, "m2");
        s.reject_unknown();
        m.pressure_points.push_back(p);
        ++k;
    }

    Section loads = section(root, "loads", file, false);
    if (loads.present()) {
        LoadSpec& l = m.loads;
        l.filter_window_s = loads.number_or("filter_window", l.filter_window_s, 0.0, 1e4, "s");
        l.approach_distance_m = loads.number_or("approach_distance", 0.0, 0.0, 1e4, "m");
        if (on_terrain && l.approach_distance_m > 0)  // the approach section upstream of the face, not on the dam
            for (const auto& b : c.terrain->built)
                if (b.type == "check_dam" && l.approach_distance_m < 0.5 * b.thickness_m + c.solver.dp)
                    loads.fail("approach_distance",
                               "a distance beyond the upstream face of check dam '" + b.name + "' (more than half its built " +
                                   Section::fmt(b.thickness_m) + " m thickness and a spacing: " +
                                   Section::fmt(0.5 * b.thickness_m + c.solver.dp) + " m at dp = " + Section::fmt(c.solver.dp) +
                                   " m), got " + Section::fmt(l.approach_distance_m) + " m (the section lay on the dam)");
        l.hydrodynamic_a = loads.number_or("hydrodynamic_a", l.hydrodynamic_a, 0.0, 100.0, "");
        l.hydrostatic_k = loads.number_or("hydrostatic_k", l.hydrostatic_k, 0.0, 100.0, "");
        l.kwan_alpha = loads.number_or("kwan_alpha", l.kwan_alpha, 0.0, 100.0, "");
        l.kwan_k = loads.number_or("kwan_k", l.kwan_k, 0.0, 100.0, "");
        loads.reject_unknown();
    }

    Section maps = section(root, "maps", file, false);
    if (maps.present() && !on_terrain) throw CaseError(file + ": key 'maps': needs a [terrain] table (maps lie on the DEM)");
    if (on_terrain) {
        const Raster& d = c.terrain->dem;
        const double extent = std::min(d.xmax() - d.xmin(), d.ymax() - d.ymin());
        m.maps.cell_m = maps.number_or("cell", 0.0, 0.0, extent, "m", true);
        if (!maps.has("cell")) m.maps.cell_m = 0.0;
        m.maps.inundation_depth_m = maps.number_or("inundation_depth", 0.1, 0.0, 100.0, "m");
        if (maps.has("smoothing_radius")) m.maps.smoothing_radius_m = maps.number("smoothing_radius", 0.0, extent, "m");
        if (maps.has("min_polygon_area")) m.maps.min_polygon_area_m2 = maps.number("min_polygon_area", 0.0, kInf, "m2");
        IntensityRule& r = m.maps.intensity;
        r.use_and = maps.string_or("intensity_rule", "or", {"or", "and"}) == "and";
        r.high_depth_m = maps.number_or("high_depth", r.high_depth_m, 0.0, 1000.0, "m");
        r.high_vh_m2s = maps.number_or("high_vh", r.high_vh_m2s, 0.0, 1e6, "m2/s");
        r.medium_depth_m = maps.number_or("medium_depth", r.medium_depth_m, 0.0, r.high_depth_m, "m");
        r.medium_vh_m2s = maps.number_or("medium_vh", r.medium_vh_m2s, 0.0, r.high_vh_m2s, "m2/s");
        // a high threshold lowered under the medium class's default (which then sat above it)
        for (const auto& [high, medium, value, lower] :
             {std::tuple<const char*, const char*, double, double>{"high_depth", "medium_depth", r.high_depth_m, r.medium_depth_m},
              {"high_vh", "medium_vh", r.high_vh_m2s, r.medium_vh_m2s}})
            if (maps.has(high) && !maps.has(medium) && lower > value)
                maps.fail(high, std::string("a threshold above the medium class's, or maps.") + medium + " too (its default " +
                                    Section::fmt(lower) + " is above " + Section::fmt(value) + ")");
        maps.reject_unknown();
    }
}

}  // namespace debrisflow
