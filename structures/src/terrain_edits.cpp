// Cut and fill of the DEM for deposition platforms and retention-basin floors.
#include <cmath>
#include <functional>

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

void earthworks(Raster& dem, const Polygon& area, BuiltStructure& b, const std::function<double(double, double)>& target) {
    const double cell = dem.dx * dem.dy;
    for_cells_inside(dem, area, [&](int c, int r, double x, double y) {
        double& z = dem.at(c, r);
        if (!std::isfinite(z)) return;
        const double t = target(x, y);
        if (t < z) b.cut_m3 += (z - t) * cell;
        else b.fill_m3 += (t - z) * cell;
        z = t;
    });
}

}  // namespace

std::vector<BuiltStructure> apply_terrain_edits(Raster& dem, const StructureSet& s) {
    std::vector<BuiltStructure> out;
    for (const Platform& p : s.platforms) {
        BuiltStructure b;
        b.name = p.name;
        b.type = "platform";
        b.footprint = p.area;
        double sx = 0, sy = 0, sz = 0, gx = 0, gy = 0;
        int n = 0;
        for_cells_inside(dem, p.area, [&](int c, int r, double x, double y) {
            const Raster::Sample smp = dem.sample(x, y);
            if (!std::isfinite(dem.at(c, r))) return;
            sx += x; sy += y; sz += dem.at(c, r);
            if (smp.ok) { gx += smp.dzdx; gy += smp.dzdy; }
            ++n;
        });
        if (n == 0) throw StructureError("platform '" + p.name + "': no DEM cell centre lies inside its polygon");
        const double cx = sx / n, cy = sy / n, cz = sz / n;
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
        earthworks(dem, p.area, b, target);
        out.push_back(b);
    }
    for (const Basin& bs : s.basins) {
        BuiltStructure b;
        b.name = bs.name;
        b.type = "basin";
        b.footprint = bs.area;
        double floor = 1e300;
        if (bs.floor_elevation) {
            floor = *bs.floor_elevation;
        } else {
            for_cells_inside(dem, bs.area, [&](int c, int r, double, double) {
                if (std::isfinite(dem.at(c, r))) floor = std::min(floor, dem.at(c, r));
            });
            if (floor > 1e299) throw StructureError("retention basin '" + bs.name + "': no DEM cell centre lies inside its polygon");
            floor -= bs.depth;
        }
        b.target_elevation = floor;
        earthworks(dem, bs.area, b, [floor](double, double) { return floor; });
        out.push_back(b);
    }
    return out;
}

}  // namespace debrisflow
