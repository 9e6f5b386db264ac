#include "terrain_scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <filesystem>
#include <set>
#include <sstream>

#include "debrisflow/scenarios/memory_limit.hpp"
#include "debrisflow/structures/footprint.hpp"
#include "debrisflow/terrain/columns.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/vector_io.hpp"

namespace debrisflow {

// A DEM whose cells are more than this many particle spacings wide warns (the terrain between
// cell centres is a bilinear plane).
constexpr double kCoarseDemCells = 10.0;
// Release particles per column below which a run warns that its figures are not resolved.
constexpr double kMinReleaseLayers = 4.0;
// The share by which the release's realised volume may differ from the one it asks for
// (depth x the polygon's area, a volume, a raster's sum) before a run warns.
constexpr double kReleaseVolumeTolerance = 0.02;

namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& file, const std::string& rel) {
    const fs::path p(rel);
    return p.is_absolute() ? rel : (fs::path(file).parent_path() / p).lexically_normal().string();
}

// At most one of two alternative keys.
void at_most_one(Section& s, const std::string& a, const std::string& b) {
    if (s.has(a) && s.has(b)) s.fail(a, "either " + a + " or " + b + ", not both");
}

// A feature from a vector layer, chosen by its name attribute (or the only feature).
struct LayerPick {
    Feature feature;
    bool from_layer = false;
    std::string path;  // the layer's file
    // what the feature holds, for messages ("2 polygons", "1 line")
    std::string holds() const {
        auto count = [](std::size_t n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); };
        return count(feature.polygons.size(), "polygon") + " and " + count(feature.lines.size(), "line");
    }
};

// A key given inline or as the picked feature's attribute (numeric keys may come from either).
bool given(const Section& s, const LayerPick& pick, const std::string& key) {
    return s.has(key) || (pick.from_layer && !pick.feature.attribute(key).empty());
}
// Either key, inline or in the layer, not both (a basin's depth and floor_elevation both as
// attributes were accepted, the floor ignored; the floor alone as an attribute was not read).
void at_most_one(Section& s, const LayerPick& pick, const std::string& a, const std::string& b) {
    at_most_one(s, a, b);
    if (given(s, pick, a) && given(s, pick, b))
        s.fail(a, "either " + a + " or " + b + ", not both (inline or as attributes of " + pick.path + ")");
}

// name_key: the case file's key that names the feature (name; a release's: feature).
// inline_key: the key that gives the geometry inline instead (crest, polygon, line): both are
// refused before the layer is looked up.
LayerPick pick_feature(Section& s, const std::string& name, const std::string& wkt, const std::string& inline_key,
                       const std::string& name_key = "name") {
    at_most_one(s, inline_key, "file");
    LayerPick pick;
    if (!s.has("file")) {
        for (const char* k : {"layer", "name_field"})
            if (s.has(k)) s.fail(k, "a vector layer's setting: only together with file");
        return pick;
    }
    const std::string path = resolve(s.file(), s.string_or("file", "", {}));
    pick.path = path;
    const std::string layer = s.has("layer") ? s.string_or("layer", "", {}) : "";
    const std::string field = s.has("name_field") ? s.string_or("name_field", "", {}) : "name";
    std::vector<Feature> fs;
    try {
        fs = read_features(path, wkt, layer);
    } catch (const TerrainError& e) {
        s.fail("file", std::string("a readable vector layer: ") + e.what());
    }
    std::vector<const Feature*> hits;
    for (const Feature& f : fs)
        if (!name.empty() && f.attribute(field) == name) hits.push_back(&f);
    if (hits.empty() && fs.size() == 1) hits.push_back(&fs.front());
    if (hits.size() != 1) {
        if (fs.empty()) s.fail("file", "a layer with a feature in " + path + ", which holds none");
        if (name.empty())  // an unnamed release: the layer must hold one feature, or the case names one
            s.fail("file", "one feature in " + path + ", which holds " + std::to_string(fs.size()) +
                               ": give its name (" + name_key + " = \"...\", matched against the attribute '" + field +
                               "'; name_field picks another attribute)");
        s.fail("file", "one feature with " + field + " = '" + name + "' in " + path + " (found " +
                           std::to_string(hits.size()) + " of " + std::to_string(fs.size()) +
                           " features; name_field picks another attribute than '" + field + "')");
    }
    pick.feature = *hits.front();
    pick.from_layer = true;
    return pick;
}

// A number from the case file, else from the feature's attribute of the same name, else def.
double attr_number(Section& s, const LayerPick& pick, const std::string& key, const double* def, double lo, double hi,
                   const std::string& unit, bool lo_open = false) {
    if (!s.has(key) && pick.from_layer) {
        const std::string v = pick.feature.attribute(key);
        if (!v.empty()) {
            try {
                std::size_t used = 0;
                const double d = std::stod(v, &used);
                if (used == v.size() && std::isfinite(d) && d >= lo && d <= hi && !(lo_open && d == lo)) return d;
            } catch (const std::exception&) {
            }
            s.fail(key, "a number" + Section::range_text(lo, hi, unit, lo_open) + " in the layer attribute '" + key + "', got \"" +
                            v + "\"");
        }
    }
    return s.number(key, lo, hi, unit, def, lo_open);
}

// An area must be a simple polygon: a ring that crosses itself has no well-defined inside.
void require_simple(Section& s, const std::string& key, const Polygon& p) {
    std::vector<const Ring*> rings{&p.outer};
    for (const Ring& h : p.holes) rings.push_back(&h);
    for (const Ring* r : rings) {
        Point2 at;
        if (ring_self_intersection(*r, at)) {
            std::ostringstream m;
            m.precision(10);
            m << "a polygon whose boundary does not cross or touch itself; " << (r == &p.outer ? "its outer ring" : "a hole")
              << " does at map point (" << at.x << ", " << at.y << ")";
            s.fail(key, m.str());
        }
    }
}

Polygon read_area(Section& s, const LayerPick& pick, const std::string& key) {
    at_most_one(s, key, "file");
    if (pick.from_layer) {
        if (pick.feature.polygons.size() != 1)
            s.fail("file", "a feature with exactly one polygon in " + pick.path + "; it holds " + pick.holds());
        require_simple(s, "file", pick.feature.polygons.front());
        return pick.feature.polygons.front();
    }
    Polygon p;
    p.outer = s.points(key, 3);
    require_simple(s, key, p);
    return p;
}

Polyline read_line(Section& s, const LayerPick& pick, const std::string& key) {
    at_most_one(s, key, "file");
    if (pick.from_layer) {
        if (pick.feature.lines.size() != 1)
            s.fail("file", "a feature with exactly one line in " + pick.path + "; it holds " + pick.holds());
        return pick.feature.lines.front();
    }
    return s.points(key, 2);
}

// release.depth_raster: reads the raster into the working CRS, checks its depths, warns about
// volume outside the area of interest and, without a clip polygon, takes the release footprint
// from its cells; sets scene.release.depth_raster. Returns the volume inside the area (and clip).
double read_depth_raster(Section& rel, const std::string& path, const Raster& dem, const std::vector<Polygon>& aoi,
                         ReleaseSpec& release, std::vector<std::string>& warnings) {
    DemReadOptions o;
    o.target_crs = dem.crs_wkt;  // reprojected like the DEM; a raster without a CRS is taken to be in it
    Raster d;
    try {
        d = read_dem(path, o);
    } catch (const TerrainError& e) {
        rel.fail("depth_raster", std::string("a readable raster of depths [m]: ") + e.what());
    }
    for (int r = 0; r < d.ny; ++r)
        for (int c = 0; c < d.nx; ++c)
            if (const double v = d.at(c, r); std::isfinite(v) && (v < 0 || v > 500)) {
                std::ostringstream m;
                m.precision(10);
                m << "depths in [0, 500] m (nodata for none) in " << path << "; cell (column " << c << ", row " << r
                  << ") at map point (" << d.centre_x(c) << ", " << d.centre_y(r) << ") holds " << v;
                rel.fail("depth_raster", m.str());
            }
    // nodata (or NaN) cells are no debris; one inside the debris (all four neighbours hold
    // some) is more likely a damaged cell than a hole in the release
    std::size_t holes = 0;
    for (int r = 1; r + 1 < d.ny; ++r)
        for (int c = 1; c + 1 < d.nx; ++c) {
            if (std::isfinite(d.at(c, r))) continue;
            bool closed = true;
            for (const auto& [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
                const double v = d.at(c + dc, r + dr);
                closed = closed && std::isfinite(v) && v > 0;
            }
            holes += closed;
        }
    if (holes > 0)
        warnings.push_back(rel.name() + ".depth_raster: " + std::to_string(holes) + " nodata (or NaN) cell(s) of " + path +
                           " lie inside the debris (each with debris on all four sides) and are read as no debris; fill them "
                           "if they are damaged cells");
    const std::vector<Polygon>& clip = release.area;
    const double inside = raster_volume(d, aoi, clip);
    if (!(inside > 0)) {
        const auto aoi_box = bbox_of(aoi);
        std::ostringstream m;
        m.precision(10);
        m << "a raster with depth > 0 inside the area of interest (and the release polygon, if given); " << path << " covers ["
          << d.xmin() << ", " << d.ymin() << "] - [" << d.xmax() << ", " << d.ymax() << "] in the DEM's CRS, the area of interest ["
          << aoi_box[0] << ", " << aoi_box[1] << "] - [" << aoi_box[2] << ", " << aoi_box[3] << "] (check the raster's CRS)";
        rel.fail("depth_raster", m.str());
    }
    const double all = raster_volume(d, {}, clip);
    if (all > inside * (1 + 1e-9)) {
        std::ostringstream w;
        w.precision(4);
        w << rel.name() << ".depth_raster: " << all - inside << " m3 of the " << all << " m3 of " << path
          << " lie outside the area of interest and are left out";
        warnings.push_back(w.str());
    }
    if (clip.empty()) {  // the footprint, for the maps and structures.geojson
        Raster mask = d.like(0.0);
        for (std::size_t k = 0; k < d.z.size(); ++k) mask.z[k] = std::isfinite(d.z[k]) && d.z[k] > 0 ? 1.0 : 0.0;
        release.footprint = mask_polygons(mask);
    }
    release.depth_raster = std::make_shared<const Raster>(std::move(d));
    return inside;
}

struct ReadRelease {
    ReleaseSpec spec;
    double raster_volume_inside = 0;  // a depth raster's volume inside the area of interest (and the clip)
    double volume_estimate() const {  // for the memory estimate
        if (spec.depth_raster) return raster_volume_inside;
        double v = spec.volume;
        if (v <= 0)
            for (const Polygon& p : spec.area) v += p.area() * spec.depth;
        return v;
    }
};

// A release ([release] or a [[surge]]): a polygon (inline or from a layer) with a depth or a
// volume, or a depth raster (optionally clipped by the polygon). Rejects unknown keys.
ReadRelease read_release(Section& rel, const std::string& file, const Raster& dem, const std::vector<Polygon>& aoi,
                         const std::string& wkt, std::vector<std::string>& warnings) {
    ReadRelease out;
    ReleaseSpec& spec = out.spec;
    const bool from_raster = rel.has("depth_raster");
    const LayerPick pick = pick_feature(rel, rel.has("feature") ? rel.string_or("feature", "", {}) : "", wkt, "polygon", "feature");
    if (pick.from_layer) {
        at_most_one(rel, "polygon", "file");
        if (pick.feature.polygons.empty()) {
            const Feature& f = pick.feature;
            const std::string got = !f.lines.empty() ? "a line" : !f.points.empty() ? "a point" : "no geometry";
            rel.fail("file", "a feature with a polygon in " + resolve(rel.file(), rel.string_or("file", "", {})) + ", got " + got);
        }
        spec.area = pick.feature.polygons;
        for (const Polygon& p : spec.area) require_simple(rel, "file", p);
    } else if (!from_raster || rel.has("polygon")) {
        spec.area.push_back(read_area(rel, pick, "polygon"));
    }
    if (from_raster) {
        for (const char* k : {"depth", "volume"})
            if (rel.has(k)) rel.fail(k, "either depth_raster or depth / volume, not both");
        out.raster_volume_inside =
            read_depth_raster(rel, resolve(file, rel.string_or("depth_raster", "", {})), dem, aoi, spec, warnings);
    } else {
        if (rel.has("depth") == rel.has("volume"))
            rel.fail("depth", "either depth [m] or volume [m3] (one of them), or depth_raster");
        if (rel.has("depth")) spec.depth = rel.number("depth", 0.0, 500.0, "m", nullptr, true);
        else spec.volume = rel.number("volume", 0.0, 1e9, "m3", nullptr, true);
    }
    rel.reject_unknown();
    if (!from_raster)
        for (const Polygon& p : spec.area)
            if (!polygon_within(p, aoi)) {
                const auto pb = p.bbox();
                double ax0 = 1e300, ay0 = 1e300, ax1 = -1e300, ay1 = -1e300;
                for (const Polygon& a : aoi) {
                    const auto b = a.bbox();
                    ax0 = std::min(ax0, b[0]), ay0 = std::min(ay0, b[1]), ax1 = std::max(ax1, b[2]), ay1 = std::max(ay1, b[3]);
                }
                std::ostringstream m;
                m.precision(10);
                m << file << ": key '" << rel.name() << "': the release polygon reaches outside the area of interest (the release spans ["
                  << pb[0] << ", " << pb[1] << "] - [" << pb[2] << ", " << pb[3] << "], the area [" << ax0 << ", " << ay0 << "] - ["
                  << ax1 << ", " << ay1 << "]; check the coordinates and their CRS)";
                throw CaseError(m.str());
            }
    if (spec.footprint.empty()) spec.footprint = spec.area;
    return out;
}

std::string label(const std::string& table, std::size_t k) { return table + "[" + std::to_string(k) + "]"; }

// The unit a header field names: in [brackets] or (parentheses), else after an underscore or a
// space ("time_s", "discharge m3/s"; after the first and after the last underscore both tried:
// "discharge_m3_s"); none for a bare word ("time", "Q").
std::vector<std::string> header_units(std::string f) {
    for (char& ch : f) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const auto trim = [](std::string v) {
        const auto a = v.find_first_not_of(" \t\r\""), b = v.find_last_not_of(" \t\r\"");
        return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
    };
    f = trim(f);
    for (const auto& [open, close] : {std::pair<char, char>{'[', ']'}, {'(', ')'}})
        if (const auto a = f.find(open), b = f.rfind(close); a != std::string::npos && b != std::string::npos && b > a)
            return {trim(f.substr(a + 1, b - a - 1))};
    std::vector<std::string> u;
    if (const auto a = f.find('_'); a != std::string::npos) u.push_back(f.substr(a + 1));
    if (const auto a = f.rfind('_'); a != std::string::npos) u.push_back(f.substr(a + 1));
    if (u.empty())
        if (const auto a = f.rfind(' '); a != std::string::npos) u.push_back(trim(f.substr(a + 1)));
    return u;
}

// A hydrograph header's unit for time or discharge other than s and m3/s, or "": a field's unit
// (header_units()) that is a known other one (minutes, hours, days, ms; litres, cubic feet,
// per hour or minute). Anything else in a header or a title line is no unit and the line is
// skipped ("t,Q_total", "Illgraben event 2005").
std::string foreign_unit(const std::string& time_field, const std::string& discharge_field) {
    static const std::vector<std::string> time_units = {"ms", "min", "mins", "minute", "minutes", "h", "hr", "hrs", "hour",
                                                        "hours", "d", "day", "days"};
    static const std::vector<std::string> discharge_units = {"l/s", "ls", "lps", "l_s", "ls-1", "l s-1", "l/min", "lpm",
                                                             "cfs", "ft3/s", "ft^3/s", "ft3s", "cusec", "cusecs", "gpm",
                                                             "m3/h", "m3h", "m3/min", "m3_h", "m3/hr"};
    const auto check = [](const std::string& field, const std::vector<std::string>& foreign) -> std::string {
        for (const auto& v : header_units(field))
            if (std::find(foreign.begin(), foreign.end(), v) != foreign.end()) return v;
        return "";
    };
    if (std::string u = check(time_field, time_units); !u.empty()) return u;
    return check(discharge_field, discharge_units);
}

// A hydrograph from a CSV file: the first two columns, time [s] and discharge [m3/s], separated
// by commas, or by semicolons or tabs (then a comma in a number is a decimal comma: refused).
// Lines before the first row of numbers (a header) are skipped, unless the header names another
// unit than s and m3/s (minutes, hours, ms, l/s, cfs); blank lines and '#' comments anywhere. After the first row every
// line is a row of two numbers and nothing else ("nan" and text rows are errors, not skipped).
std::vector<std::array<double, 2>> read_hydrograph_csv(Section& s, const std::string& path) {
    std::ifstream in(path);
    if (!in) s.fail("hydrograph_file", "a readable CSV file of time [s], discharge [m3/s]: cannot open " + path);
    std::vector<std::array<double, 2>> out;
    std::string line;
    auto number = [](const std::string& f, double& v) {  // the whole field a number (nan and inf included)
        try {
            std::size_t used = 0;
            v = std::stod(f, &used);
            return f.find_first_not_of(" \t\r", used) == std::string::npos;
        } catch (const std::exception&) {
            return false;
        }
    };
    for (int no = 1; std::getline(in, line); ++no) {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        const char sep = line.find(';') != std::string::npos ? ';' : line.find(',') != std::string::npos ? ',' : '\t';
        std::istringstream row(line);
        std::string a, b;
        std::getline(row, a, sep);
        std::getline(row, b, sep);
        double t = 0, q = 0;
        if (!number(a, t) && out.empty()) {  // a header
            if (const std::string u = foreign_unit(a, b); !u.empty())
                s.fail("hydrograph_file", "time in s and discharge in m3/s in " + path + ": its header (line " + std::to_string(no) +
                                              ", \"" + line + "\") names '" + u + "'; convert the columns to s and m3/s");
            continue;
        }
        if (!number(a, t) || !number(b, q)) {
            const bool decimal_comma = sep != ',' && (a.find(',') != std::string::npos || b.find(',') != std::string::npos);
            s.fail("hydrograph_file", "two numbers (time [s], discharge [m3/s]) per row in " + path + ": line " + std::to_string(no) +
                                          " is \"" + line + "\"" +
                                          (decimal_comma ? " (a decimal comma: write decimals with a point, 45.7)" : ""));
        }
        out.push_back({t, q});
    }
    return out;
}

// The hydrograph's checks: at least two points, times from 0 up, strictly increasing, finite
// discharges >= 0, some > 0.
void check_hydrograph(Section& s, const std::string& key, const std::vector<std::array<double, 2>>& h) {
    if (h.size() < 2) s.fail(key, "a hydrograph of at least two (time [s], discharge [m3/s]) points");
    double peak = 0;
    for (std::size_t k = 0; k < h.size(); ++k) {
        const std::string at = "point " + std::to_string(k + 1) + " (" + Section::fmt(h[k][0]) + " s, " + Section::fmt(h[k][1]) + " m3/s)";
        if (!std::isfinite(h[k][0]) || !std::isfinite(h[k][1])) s.fail(key, "finite numbers; " + at + " is not");
        if (h[k][0] < 0) s.fail(key, "times from 0 s up; " + at + " has a negative time");
        if (h[k][1] < 0) s.fail(key, "discharges >= 0 m3/s; " + at + " has a negative discharge");
        if (k > 0 && !(h[k][0] > h[k - 1][0])) s.fail(key, "times in increasing order; " + at + " does not follow the point before");
        peak = std::max(peak, h[k][1]);
    }
    if (!(peak > 0)) s.fail(key, "a hydrograph with some discharge > 0");
}

// The inflow's places (Inflow): the columns whose centres lie in the band one spacing wide just
// upstream of the inlet's chord, their layers ground + dp, + 2 dp, ... lowest first; and the
// velocity: given, or the peak discharge over the cross-section the places fill up to the
// given depth above the band's lowest ground.
void plan_inflow(Inflow& in, const ColumnGrid& cols, const Raster& ground, const std::vector<std::uint8_t>& blocked,
                 const std::string& where, std::vector<std::string>& warnings) {
    const double dp = cols.dp;
    const Point2 p0 = in.line.front(), p1 = in.line.back();
    const double len = std::hypot(p1.x - p0.x, p1.y - p0.y);
    if (!(len > dp)) throw CaseError(where + ": an inlet line longer than dp = " + Section::fmt(dp) + " m");
    const double tx = (p1.x - p0.x) / len, ty = (p1.y - p0.y) / len;
    double nx = ty, ny = -tx;  // downstream: towards the lower ground
    const Point2 mid{0.5 * (p0.x + p1.x), 0.5 * (p0.y + p1.y)};
    const double probe = 5 * dp;
    const Raster::Sample ahead = ground.sample(mid.x + probe * nx, mid.y + probe * ny);
    const Raster::Sample behind = ground.sample(mid.x - probe * nx, mid.y - probe * ny);
    if (ahead.ok && behind.ok && ahead.value > behind.value) {
        nx = -nx;
        ny = -ny;
    }
    in.downstream = {nx, ny};
    std::vector<std::size_t> band;
    std::size_t under_structures = 0;
    for (int b = 0; b < cols.nj; ++b)
        for (int a = 0; a < cols.ni; ++a) {
            if (!cols.inside(a, b)) continue;
            const double dx = cols.map_x(a) - p0.x, dy = cols.map_y(b) - p0.y;
            const double along = dx * tx + dy * ty, across = dx * nx + dy * ny;
            if (along < 0 || along > len || across <= -dp || across > 0) continue;
            if (blocked[cols.index(a, b)]) {
                ++under_structures;
                continue;
            }
            band.push_back(cols.index(a, b));
        }
    if (under_structures > 0 && !band.empty())
        warnings.push_back(where + ": " + std::to_string(under_structures) + " of the inlet band's " +
                           std::to_string(under_structures + band.size()) +
                           " columns lie under a structure (a dam's or a wall's): the hydrograph enters through the other " +
                           std::to_string(band.size()) + " only; move the inlet off the structure");
    if (band.empty())
        throw CaseError(where + ": the inlet line crosses no column of the area of interest outside the structures at dp = " +
                        Section::fmt(dp) + " m");
    double low = 1e300;
    for (std::size_t k : band) low = std::min(low, cols.ground[k]);
    // the places up to 100 layers above the lowest ground, lowest first (ties: column order)
    std::vector<std::pair<double, std::pair<std::size_t, std::uint32_t>>> places;
    for (std::size_t k : band)
        for (std::uint32_t l = 1; cols.ground[k] + l * dp <= low + 100 * dp; ++l) places.push_back({cols.ground[k] + l * dp, {k, l}});
    std::stable_sort(places.begin(), places.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& p : places) in.slots.push_back(p.second);
    in.min_slab = 0;
    for (const auto& p : places) in.min_slab += p.first <= low + 2.5 * dp ? 1 : 0;
    if (in.velocity_ms <= 0) {  // from the depth: the places below low + depth make the cross-section
        std::size_t n = 0;
        for (const auto& p : places) n += p.first <= low + in.depth_m + 0.5 * dp ? 1 : 0;
        if (n == 0)
            throw CaseError(where + ": a depth of " + Section::fmt(in.depth_m) + " m holds no particle at dp = " + Section::fmt(dp) +
                            " m: give a depth of at least dp or the velocity");
        in.velocity_ms = in.peak() / (static_cast<double>(n) * dp * dp);
    }
    const double per_slab = in.peak() * in.slab_interval_s(dp) / (dp * dp * dp);
    if (per_slab > static_cast<double>(in.slots.size()))
        throw CaseError(where + ": the peak discharge needs " + Section::fmt(per_slab) + " particles a slab, more than the " +
                        std::to_string(in.slots.size()) + " places of the band: give a larger velocity");
    // the stream's depth at the peak: the highest place a peak slab fills, above the lowest ground
    const auto top = static_cast<std::size_t>(std::max(1.0, std::ceil(per_slab))) - 1;
    in.depth_m = places[std::min(top, places.size() - 1)].first - low + 0.5 * dp;
    in.max_particles = static_cast<std::size_t>(std::floor(in.volume() / (dp * dp * dp) + 0.5)) + 1;
}

}  // namespace

void load_terrain_scene(const toml::table& root, const std::string& file, CaseDefinition& c, double memory_limit_bytes) {
    auto scene = std::make_shared<TerrainScene>();
    SolverConfig& cfg = c.solver;
    const double dp = cfg.dp, support = 2.0 * cfg.h();

    Section ter = section(root, "terrain", file, true);
    scene->dem_path = resolve(file, ter.string_or("dem", "", {}));
    DemReadOptions ro;
    if (ter.has("crs")) ro.target_crs = ter.string_or("crs", "", {});
    try {
        scene->dem = read_dem(scene->dem_path, ro);
    } catch (const TerrainError& e) {
        ter.fail(ter.has("crs") ? "crs" : "dem", std::string("a readable DEM in a metric CRS: ") + e.what());
    }
    const Raster& dem = scene->dem;
    const std::string& wkt = dem.crs_wkt;
    // cells far wider than the particles: the terrain between their centres is a bilinear plane
    // (a 1 x 1 km cell is one flat square), so banks, steps and footprints are no finer than them
    if (const double cell = std::max(std::abs(dem.dx), std::abs(dem.dy)); cell > kCoarseDemCells * dp) {
        std::ostringstream w;
        w.precision(4);
        w << file << ": key 'terrain.dem': " << scene->dem_path << " has cells of " << cell << " m, " << cell / dp
          << " particle spacings (numerics.dp = " << dp << " m): the terrain is interpolated between cell centres that far "
          << "apart, so channels, banks and steps narrower than a cell are not in it; use a finer DEM";
        scene->warnings.push_back(w.str());
    }
    if (ter.has("aoi") == ter.has("aoi_file"))
        ter.fail("aoi", "the area of interest: either aoi = [xmin, ymin, xmax, ymax] or aoi_file (one of them)");
    if (ter.has("aoi")) {
        const toml::array* a = ter.node("aoi")->as_array();
        std::vector<double> v;
        if (a)
            for (const auto& e : *a) {
                if (auto d = e.value_exact<double>()) v.push_back(*d);
                else if (auto i = e.value_exact<int64_t>()) v.push_back(static_cast<double>(*i));
            }
        if (v.size() != 4 || !(v[2] > v[0]) || !(v[3] > v[1]))
            ter.fail("aoi", "[xmin, ymin, xmax, ymax] in map coordinates [m] with xmax > xmin and ymax > ymin");
        scene->aoi.push_back(rectangle(v[0], v[1], v[2], v[3]));
        if (ter.has("aoi_layer")) ter.fail("aoi_layer", "a layer of aoi_file: only together with aoi_file");
    } else {
        const std::string path = resolve(file, ter.string_or("aoi_file", "", {}));
        const std::string layer = ter.has("aoi_layer") ? ter.string_or("aoi_layer", "", {}) : "";
        try {
            for (const Feature& f : read_features(path, wkt, layer))
                for (const Polygon& p : f.polygons) scene->aoi.push_back(p);
        } catch (const TerrainError& e) {
            ter.fail("aoi_file", std::string("a polygon layer: ") + e.what());
        }
        if (scene->aoi.empty()) ter.fail("aoi_file", "a layer with at least one polygon (" + path + " has none)");
        for (const Polygon& p : scene->aoi) require_simple(ter, "aoi_file", p);
    }
    try {  // first: a release or a structure outside the DEM is then blamed on what it is outside of
        require_inside_dem(dem, scene->aoi);
    } catch (const TerrainError& e) {
        ter.fail(ter.has("aoi") ? "aoi" : "aoi_file", std::string("an area of interest inside the DEM: ") + e.what());
    }
    const double headroom = ter.number_or("headroom", 30.0, 0.0, 1e4, "m", true);
    cfg.domain.outflow = ter.boolean_or("outflow", true);
    ter.reject_unknown();
    const auto aoi_box = bbox_of(scene->aoi);
    const double extent = std::min(aoi_box[2] - aoi_box[0], aoi_box[3] - aoi_box[1]);
    if (dp * 3 > extent)
        throw CaseError(file + ": key 'numerics.dp': expected dp well below the size of the area of interest (" +
                        Section::fmt(extent) + " m across)");

    // Structures.
    StructureSet& st = scene->structures;
    const auto dams = array_of_tables(root, "check_dam", file);
    for (std::size_t k = 0; k < dams.size(); ++k) {
        Section s(dams[k], label("check_dam", k), file);
        CheckDam d;
        d.name = s.name_or("name", "");
        const LayerPick pick = pick_feature(s, d.name, wkt, "crest");
        d.crest = read_line(s, pick, "crest");
        d.height = attr_number(s, pick, "height", nullptr, 0.0, 200.0, "m", true);
        const double thick = 3.0, zero = 0.0;
        d.thickness = attr_number(s, pick, "thickness", &thick, 0.0, 100.0, "m", true);
        d.slit_width = attr_number(s, pick, "slit_width", &zero, 0.0, 1000.0, "m");
        d.slit_depth = attr_number(s, pick, "slit_depth", &zero, 0.0, 200.0, "m");
        if (s.has("slit_centre")) d.slit_centre = s.points("slit_centre", 1).front();
        s.reject_unknown();
        st.dams.push_back(d);
    }
    const auto plats = array_of_tables(root, "platform", file);
    for (std::size_t k = 0; k < plats.size(); ++k) {
        Section s(plats[k], label("platform", k), file);
        Platform p;
        p.name = s.name_or("name", "");
        const LayerPick pick = pick_feature(s, p.name, wkt, "polygon");
        p.area = read_area(s, pick, "polygon");
        at_most_one(s, pick, "elevation", "slope_deg");
        if (given(s, pick, "elevation"))
            p.elevation = attr_number(s, pick, "elevation", nullptr, -500.0, 9000.0, "m");
        else
            p.slope_deg = attr_number(s, pick, "slope_deg", nullptr, 0.0, 44.9, "deg");
        if (s.has("direction_deg")) p.direction_deg = s.number("direction_deg", 0.0, 360.0, "deg");
        s.reject_unknown();
        st.platforms.push_back(p);
    }
    const auto basins = array_of_tables(root, "basin", file);
    for (std::size_t k = 0; k < basins.size(); ++k) {
        Section s(basins[k], label("basin", k), file);
        Basin b;
        b.name = s.name_or("name", "");
        const LayerPick pick = pick_feature(s, b.name, wkt, "polygon");
        b.area = read_area(s, pick, "polygon");
        at_most_one(s, pick, "depth", "floor_elevation");
        if (given(s, pick, "floor_elevation")) b.floor_elevation = attr_number(s, pick, "floor_elevation", nullptr, -500.0, 9000.0, "m");
        else b.depth = attr_number(s, pick, "depth", nullptr, 0.0, 200.0, "m", true);
        const double zero = 0.0, two = 2.0;
        b.wall_height = attr_number(s, pick, "wall_height", &zero, 0.0, 100.0, "m");
        b.wall_thickness = attr_number(s, pick, "wall_thickness", &two, 0.0, 100.0, "m", true);
        b.open_edges = s.integers("open_edges", 0, 100000);
        s.reject_unknown();
        st.basins.push_back(b);
    }
    try {
        validate_structures(st, dem, scene->aoi, dp, support);
    } catch (const StructureError& e) {
        throw CaseError(file + ": " + e.what());
    }

    // Release, and further surges with their start times
    // ([release] may be left out when the event comes as [[inflow]]s or later [[surge]]s)
    const bool has_release = root.contains("release");
    if (!has_release && !root.contains("inflow") && !root.contains("surge"))
        throw CaseError(file + ": missing table [release] (the debris at the start; or give [[inflow]] hydrographs or [[surge]]s)");
    ReadRelease first;
    if (has_release) {
        Section rel = section(root, "release", file, true);
        first = read_release(rel, file, dem, scene->aoi, wkt, scene->warnings);
    }
    scene->release = first.spec;
    const double raster_volume_inside = first.raster_volume_inside;
    double release_volume = first.volume_estimate();
    std::vector<double> surge_raster_volumes;
    {
        std::size_t k = 0;
        std::set<std::string> names;
        for (const toml::table* t : array_of_tables(root, "surge", file)) {
            Section s(t, label("surge", k), file);
            Surge sg;
            sg.name = s.name_or("name", "surge " + std::to_string(k + 2));
            if (!names.insert(sg.name).second) s.fail("name", "a name of its own (two surges are called '" + sg.name + "')");
            sg.start_s = s.number("start", 0.0, 1e7, "s", nullptr, true);
            const ReadRelease r = read_release(s, file, dem, scene->aoi, wkt, scene->warnings);
            sg.spec = r.spec;
            surge_raster_volumes.push_back(r.raster_volume_inside);
            release_volume += r.volume_estimate();
            scene->surges.push_back(sg);
            ++k;
        }
    }

    // Inflows: an inlet line and a hydrograph
    {
        std::size_t k = 0;
        for (const toml::table* t : array_of_tables(root, "inflow", file)) {
            Section s(t, label("inflow", k), file);
            Inflow in;
            in.name = s.name_or("name", "inflow " + std::to_string(k + 1));
            for (const Inflow& o : scene->inflows)
                if (o.name == in.name) s.fail("name", "a name of its own (two inflows are called '" + in.name + "')");
            const LayerPick pick = pick_feature(s, in.name, wkt, "line");
            in.line = read_line(s, pick, "line");
            for (const Point2& p : in.line)
                if (!contains_any(scene->aoi, p.x, p.y)) {
                    std::ostringstream m;
                    m.precision(10);
                    m << "an inlet line inside the area of interest; its point (" << p.x << ", " << p.y << ") is outside";
                    s.fail(s.has("file") ? "file" : "line", m.str());
                }
            if (s.has("hydrograph") == s.has("hydrograph_file"))
                s.fail("hydrograph", "either hydrograph = [[t, Q], ...] or hydrograph_file (one of them)");
            if (s.has("hydrograph")) {
                for (const auto& p : s.points("hydrograph", 1)) in.hydrograph.push_back({p.x, p.y});
                check_hydrograph(s, "hydrograph", in.hydrograph);
            } else {
                in.hydrograph = read_hydrograph_csv(s, resolve(file, s.string_or("hydrograph_file", "", {})));
                check_hydrograph(s, "hydrograph_file", in.hydrograph);
            }
            if (s.has("velocity") == s.has("depth"))
                s.fail("velocity", "either velocity [m/s] (of the stream) or depth [m] (at the peak discharge), one of them");
            if (s.has("velocity")) in.velocity_ms = s.number("velocity", 0.0, 100.0, "m/s", nullptr, true);
            else in.depth_m = s.number("depth", 0.0, 100.0, "m", nullptr, true);
            s.reject_unknown();
            release_volume += in.volume();
            scene->inflows.push_back(in);
            ++k;
        }
    }

    // Before anything grows with 1/dp^2 or 1/dp^3: the column grid, the terrain and release
    // particles and the maps it would take (flat-ground terrain layers; structures left out).
    {
        const double aoi_area = [&] {
            double a = 0;
            for (const Polygon& p : scene->aoi) a += p.area();
            return a;
        }();
        const double bbox_area = (aoi_box[2] - aoi_box[0]) * (aoi_box[3] - aoi_box[1]);
        // the flow maps: the DEM's cells over the area, or [maps] cell (checked with the maps,
        // read_monitor_spec(); here only its size): 24 doubles a cell over the area's box (the
        // six maps, their scratch and smoothing arrays, the grid, the classes written at the end)
        double map_cell_area = dem.dx * dem.dy, map_area = aoi_area, per_cell = 9.0 * 8.0;
        if (const toml::node* cell = root["maps"]["cell"].node(); cell && cell->value<double>() && *cell->value<double>() > 0) {
            map_cell_area = *cell->value<double>() * *cell->value<double>();
            map_area = bbox_area;
            per_cell = 24.0 * 8.0;
        }
        check_memory(file, dp, [&](double d) {
            ParticleCounts n;
            n.grid_cells = bbox_area / (d * d);
            n.boundary = aoi_area / (d * d) * terrain_layers(2.0 * cfg.numerics.coef_h * d, d, 1.0);
            n.fluid = release_volume / (d * d * d);
            n.map_bytes = 16.0 * static_cast<double>(dem.z.size()) + per_cell * map_area / map_cell_area;
            return n;
        }, memory_limit_bytes);
    }

    // Terrain edits, columns, bodies, terrain particles, release.
    double zlo = 1e300, zhi = -1e300;
    try {
        scene->edited = dem;
        scene->built = apply_terrain_edits(scene->edited, st);
        for (const auto& b : scene->built)  // the earthworks' (a cut or a fill too deep to be meant)
            for (const auto& w : b.warnings) scene->warnings.push_back(w);
        scene->columns = make_columns(scene->edited, scene->aoi, dp);
        std::vector<std::uint8_t> blocked(scene->columns.ground.size(), 0);
        // the boundary particles, built here for the checks, the records and the domain's extent,
        // and again by build_particles() (the scene does not keep them: a large DEM has millions)
        ParticleSet ps;
        scene->terrain = add_terrain_particles(ps, scene->columns, support, cfg.rho0, 0);
        auto bodies = add_structure_bodies(ps, scene->columns, scene->edited, dem, st, 1, cfg.rho0, support, blocked);
        scene->body_names = {"terrain"};
        for (auto& b : bodies) {
            if (b.body >= 0) scene->body_names.push_back(b.name);
            for (const auto& w : b.warnings) scene->warnings.push_back(w);
            // a basin's earthworks record and its wall record are one structure
            auto same = std::find_if(scene->built.begin(), scene->built.end(),
                                     [&](const BuiltStructure& e) { return e.name == b.name; });
            if (same != scene->built.end()) {
                same->body = b.body;
                same->particles = b.particles;
                same->crest_elevation = b.crest_elevation;
                same->thickness_m = b.thickness_m;
            } else {
                scene->built.push_back(b);
            }
        }
        try {
            if (!has_release) scene->plan.count.assign(scene->columns.ground.size(), 0);  // no debris at the start
            else scene->plan = plan_release(scene->columns, scene->release, blocked);
            if (scene->release.depth_raster) scene->plan.requested_volume_m3 = raster_volume_inside;  // what the raster holds
        } catch (const TerrainError& e) {
            throw CaseError(file + ": key 'release': " + e.what());
        }
        for (std::size_t k = 0; k < scene->surges.size(); ++k) {
            Surge& sg = scene->surges[k];
            try {
                sg.plan = plan_release(scene->columns, sg.spec, blocked);
                if (sg.spec.depth_raster) sg.plan.requested_volume_m3 = surge_raster_volumes[k];
            } catch (const TerrainError& e) {
                throw CaseError(file + ": key '" + label("surge", k) + "': " + e.what());
            }
        }
        for (std::size_t k = 0; k < scene->inflows.size(); ++k)
            plan_inflow(scene->inflows[k], scene->columns, scene->edited, blocked, file + ": key '" + label("inflow", k) + "'",
                        scene->warnings);
        std::stable_sort(scene->surges.begin(), scene->surges.end(),
                         [](const Surge& a, const Surge& b) { return a.start_s < b.start_s; });
        // A flow fewer than 4 particles deep has no resolved bed friction nor deposit depth
        // (docs/verification.md: the slope study and the convergence study).
        const double layers = static_cast<double>(scene->plan.particles) / std::max<std::size_t>(1, scene->plan.columns);
        if (has_release && layers < kMinReleaseLayers) {
            std::ostringstream w;
            w.precision(3);
            w << "the release is " << layers << " particles deep on average (numerics.dp = " << dp
              << " m): at fewer than " << kMinReleaseLayers << " the bed friction, the deposit depths, the inundated area and "
                 "the loads are not resolved (docs/verification.md); use dp <= "
              << scene->plan.realised_volume_m3 / std::max(1e-300, scene->plan.area_m2) / kMinReleaseLayers << " m";
            scene->warnings.push_back(w.str());
        }
        // The particle lattice holds the columns whose centres lie inside the polygon: at a
        // coarse dp their area, and so the volume of a given depth, can fall short of the
        // polygon's (a raster's cells likewise); a volume asked for is met to a particle per column.
        auto coverage = [&](const std::string& key, const ReleaseSpec& spec, const ReleasePlan& plan) {
            double polygon_area = 0;
            for (const Polygon& p : spec.area) polygon_area += p.area();
            const double asked = spec.depth_raster ? plan.requested_volume_m3 : spec.volume > 0 ? spec.volume : spec.depth * polygon_area;
            if (!(asked > 0) || plan.particles == 0 || !(std::abs(plan.realised_volume_m3 / asked - 1) > kReleaseVolumeTolerance)) return;
            std::ostringstream w;
            w.precision(4);
            w << file << ": key '" << key << "': the release realises " << plan.realised_volume_m3 << " m3 of the " << asked
              << " m3 it asks for (" << std::showpos << 100 * (plan.realised_volume_m3 / asked - 1) << std::noshowpos
              << "%) at numerics.dp = " << dp << " m";
            if (!spec.depth_raster && spec.volume <= 0)
                w << ": its particle columns cover " << plan.area_m2 << " m2 of the polygon's " << polygon_area
                  << " m2; give volume = " << asked << " to keep the volume, or a smaller dp";
            else
                w << "; a smaller dp comes closer";
            scene->warnings.push_back(w.str());
        };
        if (has_release) coverage("release", scene->release, scene->plan);
        for (std::size_t k = 0; k < scene->surges.size(); ++k)
            coverage("surge (" + scene->surges[k].name + ")", scene->surges[k].spec, scene->surges[k].plan);
        for (std::size_t i = 0; i < ps.size(); ++i) {
            zlo = std::min(zlo, static_cast<double>(ps.z[i]));
            zhi = std::max(zhi, static_cast<double>(ps.z[i]));
        }
        scene->boundary_particles = ps.size();
    } catch (const CaseError&) {
        throw;
    } catch (const std::runtime_error& e) {
        throw CaseError(file + ": " + e.what());
    }
    scene->support = support;
    scene->rho0 = cfg.rho0;

    // Domain: the columns' box, from below the deepest terrain layer to headroom above the top.
    double ground_top = -1e300;
    for (double g : scene->columns.ground)
        if (std::isfinite(g)) ground_top = std::max(ground_top, g);
    double tallest = scene->plan.max_height_m;
    for (const Surge& sg : scene->surges) tallest = std::max(tallest, sg.plan.max_height_m);
    for (const Inflow& in : scene->inflows) tallest = std::max(tallest, in.depth_m);
    zhi = std::max(zhi, ground_top - scene->columns.frame.oz + tallest);
    cfg.domain.lo = {0.0, 0.0, zlo - dp};
    cfg.domain.hi = {scene->columns.ni * dp, scene->columns.nj * dp, zhi + headroom};
    cfg.domain.periodic = {false, false, false};
    c.terrain = scene;
}

ParticleSet scene_boundary_particles(const TerrainScene& t) {
    ParticleSet ps;
    ps.reserve(t.boundary_particles);
    add_terrain_particles(ps, t.columns, t.support, t.rho0, 0);
    std::vector<std::uint8_t> blocked(t.columns.ground.size(), 0);
    add_structure_bodies(ps, t.columns, t.edited, t.dem, t.structures, 1, t.rho0, t.support, blocked);
    return ps;
}

}  // namespace debrisflow
