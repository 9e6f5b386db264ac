#pragma once
// What a case asks to be measured during a run ([monitors], [[section]], [[pressure_point]],
// [maps]; docs/case-file.md "Monitors and maps"). Coordinates are map coordinates (the DEM's
// CRS) in terrain cases and simulation coordinates in box cases.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "debrisflow/reporting/design_loads.hpp"
#include "debrisflow/terrain/polygon.hpp"

namespace debrisflow {

/// A cross section: a polyline across the flow (plan view) with a vertical extent. Discharge is
/// the particle volume crossing it per time, positive in the direction of `downstream`.
struct SectionSpec {
    std::string name;
    Polyline line;
    double z_min = -std::numeric_limits<double>::infinity();
    double z_max = std::numeric_limits<double>::infinity();
    std::optional<double> threshold_m3s;  // arrival threshold; default: a fraction of the peak
};

/// A point on a structure's face where the pressure of the fluid against it is recorded: with
/// area_m2 = 0 the fluid pressure at the point; with an area, a pressure sensor: the mean
/// pressure over the face particles within a disc of that area centred at the face particle
/// nearest the point (a load plate's reading).
struct PressurePointSpec {
    std::string structure;  // check dam or wall name
    std::string name;
    std::array<double, 3> point{0, 0, 0};
    double area_m2 = 0;
};

/// The loaded face of a wall of a box case (dams get theirs from their geometry).
struct FaceSpec {
    std::string body;                     // wall name
    std::array<double, 3> normal{1, 0, 0};  // unit, the direction the fluid pushes the wall
    double area_m2 = 0;
    std::string approach_section;  // a section upstream: the design formulas' flow (empty: none)
};

/// Intensity classes from maximum flow depth h and maximum v h (per cell, over the run):
/// 3 high, 2 medium, 1 low (inundated), 0 none. A class holds when h > its depth OR (rule "or")
/// / AND (rule "and") v h > its v h. Defaults after the Swiss hazard-map practice for debris flows
/// (BUWAL 1997: high where h > 1 m or v h > 1 m2/s), see docs/case-file.md.
struct IntensityRule {
    bool use_and = false;
    double high_depth_m = 1.0, high_vh_m2s = 1.0;
    double medium_depth_m = 0.5, medium_vh_m2s = 0.5;
};

struct MapSpec {
    double cell_m = 0.0;             // 0: the DEM's cell size
    double inundation_depth_m = 0.1;  // inundated where the maximum flow depth exceeds it
    double min_polygon_area_m2 = -1.0;  // inundation polygons smaller than this are left out; < 0: pi R^2 (the kernel's disc)
    double smoothing_radius_m = -1.0;  // depth from a kernel of this radius; < 0: the SPH kernel's support 2h; 0: each particle's dp x dp footprint
    IntensityRule intensity;
};

struct MonitorSpec {
    double interval_s = 0.0;          // sampling interval of series and maps; 0: default (see run)
    double discharge_window_s = 1.0;  // the sections' filtered peak discharge: centred moving average [s]
    std::vector<SectionSpec> sections;
    Polyline flow_path;               // for the front; empty: a straight line down the mean slope
    double front_quantile = 0.99;     // the front is this quantile of the particles' path position
    std::vector<PressurePointSpec> pressure_points;
    std::vector<FaceSpec> faces;
    std::optional<Polygon> protected_zone;  // e.g. the village: its inundated area is reported
    std::string protected_zone_name;
    MapSpec maps;
    LoadSpec loads;
};

}  // namespace debrisflow
