#pragma once
// A north-up regular grid in a metric map CRS (DEMs, edited terrain, result maps).
// Cell (c, r) covers [x0 + c dx, x0 + (c+1) dx] x [y0 - (r+1) dy, y0 - r dy]: row 0 is the
// north edge (the GDAL convention with a negative y pixel size); values are at cell centres.
// Missing values (nodata) are NaN.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace debrisflow {

/// Bad terrain input (DEM, vector layer, area of interest): the message names the file and what is wrong.
class TerrainError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Raster {
    int nx = 0, ny = 0;
    double x0 = 0, y0 = 0;   // map coordinates of the north-west corner [m]
    double dx = 1, dy = 1;   // cell size east and south [m], both > 0
    std::vector<double> z;   // nx * ny, row-major from the north; NaN = no data
    std::string crs_wkt;     // CRS of the map coordinates (WKT), may be empty for scratch grids
    std::string source;      // where it came from (for messages)

    static constexpr double nodata() { return std::numeric_limits<double>::quiet_NaN(); }
    /// A grid of the same geometry and CRS filled with `value`.
    Raster like(double value = nodata()) const {
        Raster r = *this;
        r.z.assign(z.size(), value);
        return r;
    }
    double& at(int c, int r) { return z[static_cast<std::size_t>(r) * nx + c]; }
    double at(int c, int r) const { return z[static_cast<std::size_t>(r) * nx + c]; }
    double centre_x(int c) const { return x0 + (c + 0.5) * dx; }
    double centre_y(int r) const { return y0 - (r + 0.5) * dy; }
    double xmin() const { return x0; }
    double xmax() const { return x0 + nx * dx; }
    double ymin() const { return y0 - ny * dy; }
    double ymax() const { return y0; }
    /// Cell holding map point (x, y); false outside the grid.
    bool cell_of(double x, double y, int& c, int& r) const {
        const double u = (x - x0) / dx, v = (y0 - y) / dy;
        if (!(u >= 0 && v >= 0 && u < nx && v < ny)) return false;
        c = static_cast<int>(u);
        r = static_cast<int>(v);
        return true;
    }

    /// Bilinear interpolation between cell centres (constant beyond the outer centres, within
    /// the grid). ok = false outside the grid or next to a nodata cell; then (bad_c, bad_r) is
    /// the offending cell (or the nearest cell when outside).
    struct Sample {
        double value = nodata(), dzdx = 0, dzdy = 0;  // value and its gradient [m/m]
        bool ok = false;
        int bad_c = -1, bad_r = -1;
    };
    Sample sample(double x, double y) const {
        Sample s;
        const double u = (x - x0) / dx - 0.5, v = (y0 - y) / dy - 0.5;
        if (!(u >= -0.5 && v >= -0.5 && u <= nx - 0.5 && v <= ny - 0.5)) {
            s.bad_c = std::min(std::max(static_cast<int>(std::floor(u + 0.5)), 0), nx - 1);
            s.bad_r = std::min(std::max(static_cast<int>(std::floor(v + 0.5)), 0), ny - 1);
            return s;
        }
        const int c0 = std::min(std::max(static_cast<int>(std::floor(u)), 0), std::max(nx - 2, 0));
        const int r0 = std::min(std::max(static_cast<int>(std::floor(v)), 0), std::max(ny - 2, 0));
        const int c1 = std::min(c0 + 1, nx - 1), r1 = std::min(r0 + 1, ny - 1);
        const double fu = std::min(std::max(u - c0, 0.0), 1.0), fv = std::min(std::max(v - r0, 0.0), 1.0);
        const double a = at(c0, r0), b = at(c1, r0), c = at(c0, r1), d = at(c1, r1);
        const int cs[4] = {c0, c1, c0, c1}, rs[4] = {r0, r0, r1, r1};
        const double vals[4] = {a, b, c, d};
        for (int k = 0; k < 4; ++k)
            if (!std::isfinite(vals[k])) {
                s.bad_c = cs[k];
                s.bad_r = rs[k];
                return s;
            }
        s.value = (1 - fv) * ((1 - fu) * a + fu * b) + fv * ((1 - fu) * c + fu * d);
        const double du = (1 - fv) * (b - a) + fv * (d - c), dv = (1 - fu) * (c - a) + fu * (d - b);
        s.dzdx = c1 > c0 && u > 0 && u < nx - 1 ? du / dx : 0.0;
        s.dzdy = r1 > r0 && v > 0 && v < ny - 1 ? -dv / dy : 0.0;
        s.ok = true;
        return s;
    }
};

}  // namespace debrisflow
