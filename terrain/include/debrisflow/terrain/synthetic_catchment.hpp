#pragma once
// A synthetic torrent catchment DEM for tests, samples and the demo: a thalweg running east
// (+x) through a steep upper channel, a flatter middle reach, a fan and a gentle village area,
// with an incised parabolic channel between valley sides that opens out on the fan.
#include <string>

#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

struct CatchmentParams {
    double cell = 2.0;                 // DEM cell size [m]
    double width = 300.0;              // across the valley (y) [m]
    double upper_length = 260.0, upper_slope_deg = 30.0;   // steep upper channel
    double middle_length = 200.0, middle_slope_deg = 15.0; // flatter middle reach
    double fan_length = 200.0, fan_slope_deg = 7.0;        // fan
    double village_length = 160.0, village_slope_deg = 3.0;
    double transition = 40.0;          // length over which the slope changes between reaches [m]
    double channel_half_width = 12.0;  // [m]
    double channel_depth = 8.0;        // incision of the channel below its banks [m]
    double side_slope_deg = 25.0;      // valley sides beyond the banks
    double fan_cross_slope = 0.03;     // fan falls off to the sides (convex cone) [m/m]
    double outlet_elevation = 1000.0;  // elevation at the lower end of the thalweg [m]
    double x0 = 600000.0, y0 = 5100000.0;  // map coordinates of the south-west corner
    std::string crs = "EPSG:32632";    // a UTM zone (Alps)
};

/// Thalweg elevation at distance x from the top [m].
double catchment_thalweg(const CatchmentParams& p, double x);
/// The most cells synthetic_catchment() makes (8 bytes each, and as much again to write them).
inline constexpr double kMaxSyntheticCells = 2.0e8;
/// The DEM (throws std::invalid_argument on non-positive sizes, slopes outside (0, 60) deg, more
/// than kMaxSyntheticCells cells, or a CRS that is not projected in metres).
Raster synthetic_catchment(const CatchmentParams& p);

}  // namespace debrisflow
