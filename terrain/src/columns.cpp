#include "debrisflow/terrain/columns.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "debrisflow/core/particles.hpp"

namespace debrisflow {

bool ColumnGrid::column_of(double x, double y, int& a, int& b) const {
    const long long i = static_cast<long long>(std::floor(x / dp)) - i0;
    const long long j = static_cast<long long>(std::floor(y / dp)) - j0;
    if (i < 0 || j < 0 || i >= ni || j >= nj) return false;
    a = static_cast<int>(i);
    b = static_cast<int>(j);
    return true;
}

std::size_t ColumnGrid::active_columns() const {
    return static_cast<std::size_t>(std::count_if(ground.begin(), ground.end(), [](double g) { return std::isfinite(g); }));
}

void require_inside_dem(const Raster& dem, const std::vector<Polygon>& aoi) {
    if (aoi.empty()) throw TerrainError("area of interest: no polygon");
    const auto bb = bbox_of(aoi);
    const double tol = 1e-6 * std::max(dem.dx, dem.dy);
    if (bb[0] < dem.xmin() - tol || bb[1] < dem.ymin() - tol || bb[2] > dem.xmax() + tol || bb[3] > dem.ymax() + tol) {
        std::ostringstream s;
        s.precision(10);
        s << dem.source << ": the area of interest [" << bb[0] << ", " << bb[1] << "] - [" << bb[2] << ", " << bb[3]
          << "] reaches beyond the DEM [" << dem.xmin() << ", " << dem.ymin() << "] - [" << dem.xmax() << ", "
          << dem.ymax() << "] (check the coordinates and their CRS)";
        const bool dem_in_degrees = dem.xmin() >= -180 && dem.xmax() <= 180 && dem.ymin() >= -90 && dem.ymax() <= 90;
        if (bb[0] >= -180 && bb[2] <= 180 && bb[1] >= -90 && bb[3] <= 90 && !dem_in_degrees)
            s << "; the area's coordinates look like longitude and latitude in degrees, the DEM's are metres: give the "
                 "coordinates in the DEM's CRS, or the layer the CRS it is in (a GeoJSON file without a crs member is "
                 "WGS 84 by its standard and is reprojected)";
        throw TerrainError(s.str());
    }
}

ColumnGrid make_columns(const Raster& dem, const std::vector<Polygon>& aoi, double dp) {
    require_inside_dem(dem, aoi);
    const auto bb = bbox_of(aoi);
    ColumnGrid g;
    g.dp = dp;
    g.i0 = static_cast<long long>(std::floor(bb[0] / dp));
    g.j0 = static_cast<long long>(std::floor(bb[1] / dp));
    // counted in 64 bits before they are narrowed to the grid's int indices
    const long long ni = static_cast<long long>(std::ceil(bb[2] / dp)) - g.i0;
    const long long nj = static_cast<long long>(std::ceil(bb[3] / dp)) - g.j0;
    if (static_cast<double>(ni) * static_cast<double>(nj) > 2e9)
        throw TerrainError("area of interest: " + std::to_string(static_cast<double>(ni) * static_cast<double>(nj)) +
                           " columns at dp = " + std::to_string(dp) + " m; at most 2e9 (a larger dp)");
    g.ni = static_cast<int>(ni);
    g.nj = static_cast<int>(nj);
    g.ground.assign(static_cast<std::size_t>(g.ni) * g.nj, Raster::nodata());
    g.cos_slope.assign(g.ground.size(), 1.0);
    double zmin = 1e300;
    for (int b = 0; b < g.nj; ++b)
        for (int a = 0; a < g.ni; ++a) {
            const double x = g.map_x(a), y = g.map_y(b);
            if (!contains_any(aoi, x, y)) continue;
            const Raster::Sample s = dem.sample(x, y);
            if (!s.ok) {
                std::ostringstream m;
                m.precision(10);
                m << dem.source << ": no elevation (nodata) at DEM cell (column " << s.bad_c << ", row " << s.bad_r
                  << "), needed at map point (" << x << ", " << y << ") inside the area of interest";
                throw TerrainError(m.str());
            }
            if (!(s.value >= kLowestGround && s.value <= kHighestGround)) {
                std::ostringstream m;
                m.precision(10);
                m << dem.source << ": elevation " << s.value << " m near DEM cell (column "
                  << static_cast<long long>(std::floor((x - dem.x0) / dem.dx)) << ", row "
                  << static_cast<long long>(std::floor((dem.y0 - y) / dem.dy)) << "), at map point (" << x << ", " << y
                  << ") inside the area of interest: expected elevations in [" << kLowestGround << ", " << kHighestGround
                  << "] m; an undeclared nodata value (-9999, -32767, 3.4e38)? declare it (gdal_translate -a_nodata VALUE) "
                     "or fill the cells"
                  << (s.value > kHighestGround && s.value < 1e6
                          ? "; or elevations in cm (or another unit): the DEM's values are metres"
                          : "");
                throw TerrainError(m.str());
            }
            g.ground[g.index(a, b)] = s.value;
            g.cos_slope[g.index(a, b)] = 1.0 / std::sqrt(1.0 + s.dzdx * s.dzdx + s.dzdy * s.dzdy);
            zmin = std::min(zmin, s.value);
        }
    if (zmin > 1e299) throw TerrainError("area of interest: it holds no lattice column at dp = " + std::to_string(dp) + " m");
    g.frame.ox = static_cast<double>(g.i0) * dp;
    g.frame.oy = static_cast<double>(g.j0) * dp;
    g.frame.oz = std::floor(zmin);
    return g;
}

int terrain_layers(double support, double dp, double cos_slope) {
    const double c = std::max(cos_slope, 0.25);  // beyond 75 deg the DEM is a cliff: cap the stack
    return std::max(1, static_cast<int>(std::ceil(support / (dp * c) - 1e-9)));
}

int cliff_layers(const ColumnGrid& cols, int a, int b, double support) {
    const int r = static_cast<int>(std::floor(support / cols.dp + 1e-9));
    const double g = cols.ground[cols.index(a, b)];
    double low = g;
    for (int db = -r; db <= r; ++db)
        for (int da = -r; da <= r; ++da) {
            const int ia = a + da, ib = b + db;
            if (ia < 0 || ib < 0 || ia >= cols.ni || ib >= cols.nj) continue;
            if ((da * da + db * db) * cols.dp * cols.dp > support * support + 1e-12 || !cols.inside(ia, ib)) continue;
            low = std::min(low, cols.ground[cols.index(ia, ib)]);
        }
    // the stack's lowest particle at most one spacing above that ground: no opening a particle
    // could pass (where terrain_layers() already reaches that deep, as on any slope up to its
    // cap, this adds nothing)
    return static_cast<int>(std::ceil((g - low) / cols.dp - 1e-9));
}

StackStats add_terrain_particles(ParticleSet& ps, const ColumnGrid& cols, double support, double rho0, std::uint16_t body) {
    StackStats st;
    st.min_layers = 1 << 30;
    const double m = rho0 * cols.dp * cols.dp * cols.dp;
    for (int b = 0; b < cols.nj; ++b)
        for (int a = 0; a < cols.ni; ++a) {
            if (!cols.inside(a, b)) continue;
            const std::size_t k = cols.index(a, b);
            const int n = std::max(terrain_layers(support, cols.dp, cols.cos_slope[k]), cliff_layers(cols, a, b, support));
            st.min_layers = std::min(st.min_layers, n);
            st.max_layers = std::max(st.max_layers, n);
            const double x = cols.map_x(a) - cols.frame.ox, y = cols.map_y(b) - cols.frame.oy;
            const double z = cols.ground[k] - cols.frame.oz;
            for (int l = 0; l < n; ++l) ps.add(x, y, z - l * cols.dp, m, rho0, Kind::Boundary, body);
            st.particles += static_cast<std::size_t>(n);
        }
    if (st.particles == 0) st.min_layers = 0;
    return st;
}

}  // namespace debrisflow
