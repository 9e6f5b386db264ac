#include "debrisflow/terrain/synthetic_catchment.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "debrisflow/terrain/raster_io.hpp"

#include <ogr_spatialref.h>

namespace debrisflow {

namespace {
constexpr double kDeg = M_PI / 180.0;

double total_length(const CatchmentParams& p) {
    return p.upper_length + p.middle_length + p.fan_length + p.village_length;
}

// Slope angle along the thalweg, changing linearly over `transition` at each reach boundary.
double slope_at(const CatchmentParams& p, double x) {
    const double b[3] = {p.upper_length, p.upper_length + p.middle_length,
                         p.upper_length + p.middle_length + p.fan_length};
    const double s[4] = {p.upper_slope_deg, p.middle_slope_deg, p.fan_slope_deg, p.village_slope_deg};
    double a = s[0];
    for (int k = 0; k < 3; ++k) {
        const double f = std::clamp((x - (b[k] - 0.5 * p.transition)) / std::max(p.transition, 1e-9), 0.0, 1.0);
        a += f * (s[k + 1] - s[k]);
    }
    return a * kDeg;
}
}  // namespace

double catchment_thalweg(const CatchmentParams& p, double x) {
    // z(x) = z_outlet + integral from x to L of tan(slope)
    const double L = total_length(p);
    x = std::clamp(x, 0.0, L);
    const double step = std::min({0.25, p.cell / 2, std::max(p.transition, 1e-9) / 8});  // small flumes too
    const int n = std::max(1, static_cast<int>(std::ceil((L - x) / step)));
    const double h = (L - x) / n;
    double z = 0;
    for (int k = 0; k < n; ++k) z += std::tan(slope_at(p, x + (k + 0.5) * h)) * h;  // midpoint rule
    return p.outlet_elevation + z;
}

Raster synthetic_catchment(const CatchmentParams& p) {
    for (double v : {p.cell, p.width, p.upper_length, p.middle_length, p.fan_length, p.village_length,
                     p.channel_half_width})
        if (!(v > 0)) throw std::invalid_argument("synthetic catchment: sizes must be positive");
    for (double a : {p.upper_slope_deg, p.middle_slope_deg, p.fan_slope_deg, p.village_slope_deg, p.side_slope_deg})
        if (!(a > 0 && a < 60)) throw std::invalid_argument("synthetic catchment: slopes must lie in (0, 60) deg");
    const double L = total_length(p);
    // a DEM that fits in memory (a cell of 1 cm made 8e9 cells and ran on, writing nothing)
    const double cells = std::ceil(L / p.cell) * std::ceil(p.width / p.cell);
    if (cells > kMaxSyntheticCells) {
        std::ostringstream m;
        m.precision(3);
        m << "synthetic catchment: cell = " << p.cell << " m makes " << cells << " cells over " << L << " x " << p.width
          << " m; expected a cell of at least " << std::sqrt(L * p.width / kMaxSyntheticCells) << " m (at most "
          << kMaxSyntheticCells << " cells)";
        throw std::invalid_argument(m.str());
    }
    Raster r;
    r.nx = static_cast<int>(std::ceil(L / p.cell));
    r.ny = static_cast<int>(std::ceil(p.width / p.cell));
    r.dx = r.dy = p.cell;
    r.x0 = p.x0;
    r.y0 = p.y0 + r.ny * p.cell;
    r.crs_wkt = crs_wkt_from(p.crs, "synthetic catchment");
    {  // its coordinates are metres (x0, y0 and the cells): a geographic CRS would call them degrees
        OGRSpatialReference srs;
        srs.importFromWkt(r.crs_wkt.c_str());
        if (!srs.IsProjected() || std::abs(srs.GetLinearUnits() - 1.0) > 1e-9)
            throw std::invalid_argument("synthetic catchment: crs = " + p.crs + " is " +
                                        (srs.IsGeographic() ? std::string("geographic (degrees)") : std::string("not in metres")) +
                                        "; the DEM's coordinates and cells are metres: expected a projected CRS in metres, e.g. "
                                        "EPSG:32632");
    }
    r.source = "synthetic catchment";
    r.z.assign(static_cast<std::size_t>(r.nx) * r.ny, 0.0);
    // thalweg profile on the cell centres
    std::vector<double> zt(r.nx);
    for (int c = 0; c < r.nx; ++c) zt[c] = catchment_thalweg(p, (c + 0.5) * p.cell);
    const double fan_start = p.upper_length + p.middle_length;
    const double side = std::tan(p.side_slope_deg * kDeg);
    for (int c = 0; c < r.nx; ++c) {
        const double x = (c + 0.5) * p.cell;
        // the channel incision fades out over the first quarter of the fan; the valley sides open out
        const double open = std::clamp((x - fan_start) / (0.25 * p.fan_length), 0.0, 1.0);
        const double depth = p.channel_depth * (1.0 - open);
        const double side_k = side * (1.0 - open);
        const double cross = p.fan_cross_slope * open;
        for (int rr = 0; rr < r.ny; ++rr) {
            const double y = std::abs(r.centre_y(rr) - (p.y0 + 0.5 * p.width));
            const double b = p.channel_half_width;
            double z = zt[c];
            if (y < b) z += depth * (y / b) * (y / b);
            else z += depth + (y - b) * side_k;
            z -= cross * y;
            r.at(c, rr) = z;
        }
    }
    return r;
}

}  // namespace debrisflow
