// Check dams and basin walls as solid bodies of boundary particles in the terrain columns.
#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/structures/footprint.hpp"
#include "debrisflow/structures/structures.hpp"

namespace debrisflow {

namespace {

// Stacks solid particles in every column whose centre is within `half` of `lines` (and passes
// `keep`), from ground + dp up to top(column) (the body's top surface lies within dp/2 of it).
// Returns the particle count.
std::size_t stack_body(ParticleSet& ps, const ColumnGrid& cols, const std::vector<Polyline>& lines, double half,
                       const std::function<double(double x, double y, double ground)>& top, std::uint16_t body,
                       double rho0, std::vector<std::uint8_t>& blocked) {
    double bb[4] = {1e300, 1e300, -1e300, -1e300};
    for (const Polyline& l : lines)
        for (const Point2& p : l) {
            bb[0] = std::min(bb[0], p.x - half); bb[1] = std::min(bb[1], p.y - half);
            bb[2] = std::max(bb[2], p.x + half); bb[3] = std::max(bb[3], p.y + half);
        }
    int a0 = 0, b0 = 0, a1 = cols.ni - 1, b1 = cols.nj - 1;  // the bbox clamped into the grid
    cols.column_of(std::max(bb[0], cols.map_x(0)), std::max(bb[1], cols.map_y(0)), a0, b0);
    cols.column_of(std::min(bb[2], cols.map_x(cols.ni - 1)), std::min(bb[3], cols.map_y(cols.nj - 1)), a1, b1);
    const double dp = cols.dp, m = rho0 * dp * dp * dp;
    std::size_t n = 0;
    for (int b = b0; b <= b1; ++b)
        for (int a = a0; a <= a1; ++a) {
            if (!cols.inside(a, b)) continue;
            const double x = cols.map_x(a), y = cols.map_y(b);
            double d = 1e300;
            for (const Polyline& l : lines) d = std::min(d, nearest_on_polyline(l, x, y).distance);
            if (d > half) continue;
            const std::size_t k = cols.index(a, b);
            const double g = cols.ground[k];
            const long long layers = std::llround((top(x, y, g) - g) / dp);
            if (layers <= 0) continue;
            for (long long l = 1; l <= layers; ++l)
                ps.add(x - cols.frame.ox, y - cols.frame.oy, g + l * dp - cols.frame.oz, m, rho0, Kind::Boundary, body);
            n += static_cast<std::size_t>(layers);
            blocked[k] = 1;
        }
    return n;
}

}  // namespace

std::vector<BuiltStructure> add_structure_bodies(ParticleSet& ps, const ColumnGrid& cols, const Raster& edited,
                                                 const Raster& original, const StructureSet& s, int first_body,
                                                 double rho0, double support, std::vector<std::uint8_t>& blocked) {
    std::vector<BuiltStructure> out;
    int body = first_body;
    const double dp = cols.dp;
    auto ground = [&](const Raster& r, const Point2& p, const std::string& label) {
        const Raster::Sample smp = r.sample(p.x, p.y);
        if (!smp.ok)
            throw StructureError(label + ": no ground elevation at (" + number_text(p.x) + ", " + number_text(p.y) + ") (outside the DEM or nodata)");
        return smp.value;
    };
    for (const CheckDam& d : s.dams) {
        const std::string label = "check dam '" + d.name + "'";
        BuiltStructure b;
        b.name = d.name;
        b.type = "check_dam";
        b.body = body;
        const double len = polyline_length(d.crest);
        const int samples = std::max(8, static_cast<int>(std::ceil(len / (0.25 * dp))));
        const double ds = len / samples;
        // lowest ground along the crest line (the thalweg crossing) sets the crest elevation
        double zmin = 1e300, s_low = 0;
        std::vector<double> zg(samples + 1);
        for (int k = 0; k <= samples; ++k) {
            zg[k] = ground(edited, point_at_arc(d.crest, k * ds), label);
            if (zg[k] < zmin) { zmin = zg[k]; s_low = k * ds; }
        }
        const double crest = zmin + d.height;
        b.crest_elevation = crest;
        const double s_slit = d.slit_centre ? nearest_on_polyline(d.crest, d.slit_centre->x, d.slit_centre->y).arc : s_low;
        auto top_at_arc = [&](double s) {
            return d.slit_width > 0 && std::abs(s - s_slit) <= 0.5 * d.slit_width ? crest - d.slit_depth : crest;
        };
        for (int k = 0; k < samples; ++k) {  // face area: trapezoids of (top - ground)+
            const double h0 = std::max(0.0, top_at_arc(k * ds) - zg[k]), h1 = std::max(0.0, top_at_arc((k + 1) * ds) - zg[k + 1]);
            b.face_area_m2 += 0.5 * (h0 + h1) * ds;
        }
        if (zg.front() < crest || zg.back() < crest)
            b.warnings.push_back(label + ": the crest line does not reach the banks (ground at its ends " + number_text(zg.front()) +
                                 " m and " + number_text(zg.back()) + " m, crest " + number_text(crest) + " m): debris can pass around it");
        // downstream normal: of the two normals to the chord, the one towards lower ground
        const Point2 p0 = d.crest.front(), p1 = d.crest.back(), pl = point_at_arc(d.crest, s_low);
        double tx = p1.x - p0.x, ty = p1.y - p0.y;
        const double tl = std::hypot(tx, ty);
        tx /= tl;
        ty /= tl;
        double nx = ty, ny = -tx;
        const double probe = std::max(3.0 * d.thickness, 5.0 * dp);
        const Raster::Sample ahead = edited.sample(pl.x + probe * nx, pl.y + probe * ny);
        const Raster::Sample behind = edited.sample(pl.x - probe * nx, pl.y - probe * ny);
        if (ahead.ok && behind.ok && ahead.value > behind.value) { nx = -nx; ny = -ny; }
        b.downstream = {nx, ny};
        const double half = body_half_width(d.thickness, dp, support);
        b.thickness_m = 2 * half;
        if (2 * half > d.thickness + 1e-9)
            b.warnings.push_back(label + ": built " + number_text(2 * half) + " m thick (the kernel support) instead of " +
                                 number_text(d.thickness) + " m");
        if (d.slit_width > 0 && d.slit_width < 2 * dp)  // a column is open where its centre is in the slit
            b.warnings.push_back(label + ": slit_width = " + number_text(d.slit_width) + " m is under two particle spacings "
                                 "(numerics.dp = " + number_text(dp) + " m): the slit is built of whole columns, "
                                 "0 to " + number_text(std::ceil(d.slit_width / dp) * dp) + " m wide, while its face area counts " +
                                 number_text(d.slit_width) + " m; use dp <= " + number_text(d.slit_width / 2) + " m");
        if (d.height < 2 * dp)
            b.warnings.push_back(label + ": " + number_text(d.height) + " m high, under two particle spacings (numerics.dp = " + number_text(dp) +
                                 " m): its face, its loads and what it retains are not resolved; use dp <= " + number_text(d.height / 4) +
                                 " m (4 particles up its face)");
        b.footprint = buffer_polyline(d.crest, half);
        b.particles = stack_body(ps, cols, {d.crest}, half,
                                 [&](double x, double y, double) { return top_at_arc(nearest_on_polyline(d.crest, x, y).arc); },
                                 static_cast<std::uint16_t>(body), rho0, blocked);
        if (b.particles == 0) throw StructureError(label + ": no particles: the crest lies on no terrain column above the ground");
        out.push_back(b);
        ++body;
    }
    for (const Basin& bs : s.basins) {
        BuiltStructure b;
        b.name = bs.name;
        b.type = "basin";
        b.footprint = bs.area;
        if (bs.wall_height <= 0) {
            out.push_back(b);
            continue;
        }
        const std::string label = "retention basin '" + bs.name + "'";
        b.body = body;
        std::vector<Polyline> edges;
        const std::size_t n = bs.area.outer.size();
        for (std::size_t e = 0; e < n; ++e)
            if (std::find(bs.open_edges.begin(), bs.open_edges.end(), static_cast<int>(e)) == bs.open_edges.end())
                edges.push_back({bs.area.outer[e], bs.area.outer[(e + 1) % n]});
        const double half = body_half_width(bs.wall_thickness, dp, support);
        b.thickness_m = 2 * half;
        double top_max = -1e300;
        b.particles = stack_body(
            ps, cols, edges, half,
            [&](double x, double y, double) {
                const double t = ground(original, {x, y}, label) + bs.wall_height;
                top_max = std::max(top_max, t);
                return t;
            },
            static_cast<std::uint16_t>(body), rho0, blocked);
        b.crest_elevation = top_max;
        out.push_back(b);
        ++body;
    }
    return out;
}

}  // namespace debrisflow
