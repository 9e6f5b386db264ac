#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "debrisflow/structures/footprint.hpp"
#include "debrisflow/structures/structures.hpp"

namespace debrisflow {

namespace {

struct Named {
    std::string label;  // "check dam 'Dam1'"
    Polygon footprint;
    std::string why = {};  // why the footprint is wider than asked, for the messages ("" if it is not)
};

[[noreturn]] void fail(const std::string& label, const std::string& what) { throw StructureError(label + ": " + what); }

// A wall is built at least the kernel support thick (rounded up to dp): say so where that is
// more than the thickness asked for, since a coarser dp then widens the footprint.
std::string widened(double thickness, double half, double dp) {
    if (!(2 * half > thickness + 1e-9)) return "";
    return " (built " + number_text(2 * half) + " m thick, the kernel support at numerics.dp = " + number_text(dp) + " m, instead of " +
           number_text(thickness) + " m: a smaller dp narrows it)";
}

void check_ring(const std::string& label, const Ring& r) {
    if (r.size() < 3) fail(label, "the polygon needs at least 3 vertices");
    if (!is_simple_ring(r)) fail(label, "the polygon is not simple (its edges cross each other or it has no area)");
}

}  // namespace

void validate_structures(const StructureSet& s, const Raster& dem, const std::vector<Polygon>& aoi, double dp,
                         double support) {
    std::vector<Named> all;
    std::set<std::string> names;
    auto add_name = [&](const std::string& label, const std::string& name) {
        if (name.empty()) fail(label, "every structure needs a name");
        if (!names.insert(name).second) fail(label, "the name is used by another structure");
    };
    for (const CheckDam& d : s.dams) {
        const std::string label = "check dam '" + d.name + "'";
        add_name(label, d.name);
        if (d.crest.size() < 2) fail(label, "the crest line needs at least 2 points");
        const Polyline& c = d.crest;
        if (std::none_of(c.begin(), c.end(), [&](const Point2& p) { return dem.sample(p.x, p.y).ok; }))
            fail(label, "it does not touch the DEM (no crest point lies on it, DEM " + dem.source +
                            "): check its coordinates and their CRS");
        if (!(polyline_length(d.crest) > dp))
            fail(label, "its crest line is " + number_text(polyline_length(d.crest)) + " m long, not longer than dp = " + number_text(dp) +
                            " m (expected a crest of at least two distinct points, longer than one particle spacing)");
        if (!(d.height > 0)) fail(label, "height must be > 0 m");
        if (!(d.thickness > 0)) fail(label, "thickness must be > 0 m");
        if (d.slit_width < 0) fail(label, "slit_width must be >= 0 m");
        if (d.slit_depth < 0 || d.slit_depth > d.height + 1e-9)
            fail(label, "slit_depth must lie in [0, height]: slit_depth = " + number_text(d.slit_depth) + " m, height = " + number_text(d.height) + " m");
        if (d.slit_width >= polyline_length(d.crest))
            fail(label, "slit_width must be shorter than the crest: slit_width = " + number_text(d.slit_width) + " m, crest " +
                            number_text(polyline_length(d.crest)) + " m long");
        if ((d.slit_width > 0) != (d.slit_depth > 0)) fail(label, "a slit needs both slit_width and slit_depth > 0");
        if (!polyline_is_simple(d.crest))
            fail(label, "the crest line folds back on itself or crosses itself (its face would count twice): draw each "
                        "stretch of the crest once");
        if (d.slit_centre) {
            const double off = nearest_on_polyline(d.crest, d.slit_centre->x, d.slit_centre->y).distance;
            if (off > 0.5 * std::max(d.thickness, dp))
                fail(label, "slit_centre must lie on the crest line: it is " + number_text(off) + " m from it");
        }
        const double half = body_half_width(d.thickness, dp, support);
        all.push_back({label, buffer_polyline(d.crest, half), widened(d.thickness, half, dp)});
    }
    for (const Platform& p : s.platforms) {
        const std::string label = "platform '" + p.name + "'";
        add_name(label, p.name);
        check_ring(label, p.area.outer);
        if (!p.elevation && !(p.slope_deg >= 0 && p.slope_deg < 45)) fail(label, "slope_deg must lie in [0, 45) deg");
        all.push_back({label, p.area});
    }
    for (const Basin& b : s.basins) {
        const std::string label = "retention basin '" + b.name + "'";
        add_name(label, b.name);
        check_ring(label, b.area.outer);
        if (!b.floor_elevation && !(b.depth > 0)) fail(label, "needs depth > 0 m or a floor_elevation");
        if (b.wall_height < 0) fail(label, "wall_height must be >= 0 m");
        if (b.wall_height > 0 && !(b.wall_thickness > 0)) fail(label, "wall_thickness must be > 0 m");
        for (std::size_t k = 0; k < b.open_edges.size(); ++k)
            if (std::count(b.open_edges.begin(), b.open_edges.begin() + static_cast<std::ptrdiff_t>(k), b.open_edges[k]) > 0)
                fail(label, "open edge " + std::to_string(b.open_edges[k]) + " is listed twice");
        if (b.wall_height > 0 && b.open_edges.size() >= b.area.outer.size())
            fail(label, "every rim edge is open, so no wall is built for wall_height = " + number_text(b.wall_height) +
                            " m: close an edge, or give wall_height = 0 for a basin without a wall");
        for (int e : b.open_edges)
            if (e < 0 || e >= static_cast<int>(b.area.outer.size()))
                fail(label, "open edge " + std::to_string(e) + " does not exist (the rim has " +
                                std::to_string(b.area.outer.size()) + " edges, numbered from 0)");
        const double half = body_half_width(b.wall_thickness, dp, support);
        all.push_back({label, b.wall_height > 0 ? grow_polygon(b.area, half) : b.area,
                       b.wall_height > 0 ? widened(b.wall_thickness, half, dp) : std::string()});
    }
    const Polygon dem_box = rectangle(dem.xmin(), dem.ymin(), dem.xmax(), dem.ymax());
    for (const Named& n : all) {
        const auto bb = n.footprint.bbox();
        std::ostringstream where;
        where.precision(10);
        where << "[" << bb[0] << ", " << bb[1] << "] - [" << bb[2] << ", " << bb[3] << "]";
        if (!polygons_overlap(n.footprint, dem_box))
            fail(n.label, "it does not touch the DEM (footprint " + where.str() + ", DEM " + dem.source +
                              "): check its coordinates and their CRS");
        if (!polygon_within(n.footprint, aoi))
            fail(n.label, "its footprint " + where.str() + n.why +
                              " crosses the boundary of the area of interest; move it or enlarge the area");
    }
    for (std::size_t a = 0; a < all.size(); ++a)
        for (std::size_t b = a + 1; b < all.size(); ++b)
            if (polygons_overlap(all[a].footprint, all[b].footprint))
                fail(all[a].label, "it overlaps " + all[b].label +
                                          "; the structures of one case stand apart (a matrix's base case may hold "
                                          "overlapping candidates that no group combines: check or run the matrix file)");
}

}  // namespace debrisflow
