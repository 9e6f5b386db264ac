// Cut and fill of the DEM for deposition platforms and retention-basin floors.
#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <functional>
#include <string>

#include "debrisflow/structures/footprint.hpp"
#include "debrisflow/structures/structures.hpp"

namespace debrisflow {

namespace {

constexpr double kDeg = M_PI / 180.0;

template <class F>
void for_cells_inside(const Raster& dem, const Polygon& area, const F& f) {
    const auto bb = area.bbox();
    for (int r = 0; r < dem.ny; ++r) {
        const double y = dem.centre_y(r);
        if (y < bb[1] || y > bb[3]) continue;
        for (int c = 0; c < dem.nx; ++c) {
            const double x = dem.centre_x(c);
            if (x >= bb[0] && x <= bb[2] && area.contains(x, y)) f(c, r, x, y);
        }
    }
}

// Earthworks deeper than this are unlikely for a platform or a basin: an elevation given as a
// height above the ground (5 m for 1125 m), or in another datum.
constexpr double kDeepEarthworkM = 30.0;

// Cuts and fills the cells inside `area` to `target`; warns of a cut or a fill deeper than
// kDeepEarthworkM, naming the ground it was measured against.
void earthworks(Raster& dem, const Polygon& area, BuiltStructure& b, const std::string& label,
                const std::function<double(double, double)>& target) {
    const double cell = dem.dx * dem.dy;
    double deepest_cut = 0, deepest_fill = 0, lo = 1e300, hi = -1e300;
    for_cells_inside(dem, area, [&](int c, int r, double x, double y) {
        double& z = dem.at(c, r);
        if (!std::isfinite(z)) return;
        const double t = target(x, y);
        lo = std::min(lo, z);
        hi = std::max(hi, z);
        if (t < z) b.cut_m3 += (z - t) * cell;
        else b.fill_m3 += (t - z) * cell;
        deepest_cut = std::max(deepest_cut, z - t);
        deepest_fill = std::max(deepest_fill, t - z);
        z = t;
    });
    if (std::max(deepest_cut, deepest_fill) > kDeepEarthworkM)
        b.warnings.push_back(label + ": it " + (deepest_cut > deepest_fill ? "cuts up to " + number_text(deepest_cut) + " m into"
                                                                           : "fills up to " + number_text(deepest_fill) + " m above") +
                             " the ground under it (" + number_text(lo) + " - " + number_text(hi) + " m, target " +
                             number_text(b.target_elevation) + " m): over " + number_text(kDeepEarthworkM) +
                             " m is unlikely for earthworks; elevations are absolute, in m of the DEM's datum, not heights "
                             "above the ground");
}

}  // namespace

std::vector<BuiltStructure> apply_terrain_edits(Raster& dem, const StructureSet& s) {
    std::vector<BuiltStructure> out;
    for (const Platform& p : s.platforms) {
        BuiltStructure b;
        b.name = p.name;
        b.type = "platform";
        b.footprint = p.area;
        // the ground under it: its cell centres, and the plane fitted to them by least squares
        // (its gradient is the mean fall; the sampler's gradients at the cell centres are
        // one-sided differences, and their mean tilted a platform on a symmetric channel by 14 deg)
        std::vector<std::array<double, 3>> ground;
        for_cells_inside(dem, p.area, [&](int c, int r, double x, double y) {
            if (std::isfinite(dem.at(c, r))) ground.push_back({x, y, dem.at(c, r)});
        });
        if (ground.empty()) throw StructureError("platform '" + p.name + "': no DEM cell centre lies inside its polygon");
        const double n = static_cast<double>(ground.size());
        double cx = 0, cy = 0, cz = 0;
        for (const auto& g : ground) cx += g[0] / n, cy += g[1] / n, cz += g[2] / n;
        double sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
        for (const auto& g : ground) {
            const double x = g[0] - cx, y = g[1] - cy, z = g[2] - cz;
            sxx += x * x, sxy += x * y, syy += y * y, sxz += x * z, syz += y * z;
        }
        double gx = 0, gy = 0;
        if (const double det = sxx * syy - sxy * sxy; det > 1e-12 * (sxx * syy + 1e-300)) {
            gx = (sxz * syy - syz * sxy) / det;
            gy = (syz * sxx - sxz * sxy) / det;
        } else {  // one row or column of cells: the sampler's gradient at the centre
            const Raster::Sample smp = dem.sample(cx, cy);
            if (smp.ok) gx = smp.dzdx, gy = smp.dzdy;
        }
        std::function<double(double, double)> target;
        if (p.elevation) {
            const double e = *p.elevation;
            target = [e](double, double) { return e; };
            b.target_elevation = e;
        } else {
            // fall line: azimuth clockwise from north -> unit vector (sin az, cos az)
            double ux = -gx, uy = -gy;
            if (p.direction_deg) {
                ux = std::sin(*p.direction_deg * kDeg);
                uy = std::cos(*p.direction_deg * kDeg);
            }
            const double len = std::hypot(ux, uy);
            if (len > 0) { ux /= len; uy /= len; } else { ux = 1; uy = 0; }
            const double t = std::tan(p.slope_deg * kDeg);
            target = [=](double x, double y) { return cz - t * ((x - cx) * ux + (y - cy) * uy); };
            b.target_elevation = cz;
        }
        earthworks(dem, p.area, b, "platform '" + p.name + "'", target);
        out.push_back(b);
    }
    for (const Basin& bs : s.basins) {
        BuiltStructure b;
        b.name = bs.name;
        b.type = "basin";
        b.footprint = bs.area;
        const std::string label = "retention basin '" + bs.name + "'";
        double lowest = 1e300;  // the lowest ground inside: the floor lies depth below it
        for_cells_inside(dem, bs.area, [&](int c, int r, double, double) {
            if (std::isfinite(dem.at(c, r))) lowest = std::min(lowest, dem.at(c, r));
        });
        if (lowest > 1e299) throw StructureError(label + ": no DEM cell centre lies inside its polygon");
        const double floor = bs.floor_elevation ? *bs.floor_elevation : lowest - bs.depth;
        b.target_elevation = floor;
        if (bs.floor_elevation && floor > lowest)  // a basin is dug: a floor above the ground is a fill
            b.warnings.push_back(label + ": floor_elevation = " + number_text(floor) + " m lies above the lowest ground inside it (" +
                                 number_text(lowest) + " m): the basin fills instead of digging there; the floor is an "
                                 "absolute elevation (or give depth, below the lowest ground)");
        earthworks(dem, bs.area, b, label, [floor](double, double) { return floor; });
        out.push_back(b);
    }
    return out;
}

}  // namespace debrisflow
