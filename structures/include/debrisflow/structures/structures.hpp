#pragma once
// Protective structures in map coordinates: check dams, flat deposition platforms and
// retention basins. Platforms and basin floors change the DEM before particles are made
// (cut and fill); dams and basin walls are solid bodies of boundary particles with their own
// body id, stacked in the terrain columns from the ground up. See docs/case-file.md.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "debrisflow/terrain/columns.hpp"
#include "debrisflow/terrain/polygon.hpp"
#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

struct ParticleSet;

/// A bad structure: the message names the structure and what is wrong.
class StructureError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct CheckDam {
    std::string name;
    Polyline crest;           // crest line across the channel (map coordinates)
    double height = 8.0;      // crest above the lowest ground along the crest line [m]
    double thickness = 3.0;   // [m]
    double slit_width = 0.0;  // optional slit or notch [m] (0: none)
    double slit_depth = 0.0;  // below the crest [m] (= height: an open slit down to the ground)
    std::optional<Point2> slit_centre;  // default: the lowest ground point on the crest line
};

struct Platform {
    std::string name;
    Polygon area;
    std::optional<double> elevation;       // flat at this elevation [m], or
    double slope_deg = 0.0;                // a plane through the mean ground at the centroid
    std::optional<double> direction_deg;   // azimuth of its fall line (clockwise from north);
                                           // default: the mean downslope direction of the ground
};

struct Basin {
    std::string name;
    Polygon area;
    std::optional<double> floor_elevation;  // flat floor at this elevation [m], or
    double depth = 0.0;                     // floor this far below the lowest ground inside [m]
    double wall_height = 0.0;               // retaining wall along the rim, above the original ground [m]
    double wall_thickness = 2.0;            // [m]
    std::vector<int> open_edges;            // rim edges (0: first to second vertex) left open as outlet
};

struct StructureSet {
    std::vector<CheckDam> dams;
    std::vector<Platform> platforms;
    std::vector<Basin> basins;
    bool empty() const { return dams.empty() && platforms.empty() && basins.empty(); }
};

/// What was built, for the report and the monitors.
struct BuiltStructure {
    std::string name;
    std::string type;            // "check_dam", "platform", "basin"
    int body = -1;               // body id of its solid particles (-1: terrain edit only)
    std::size_t particles = 0;
    Polygon footprint;           // plan view (map coordinates)
    double crest_elevation = 0;  // dam crest / wall top (highest) [m]
    double face_area_m2 = 0;     // dam: upstream face area below the crest (slit removed)
    std::array<double, 2> downstream{0, 0};  // dam: unit horizontal normal of the face, pointing downstream
    double thickness_m = 0;      // particle thickness actually built (>= the kernel support)
    double cut_m3 = 0, fill_m3 = 0;  // platform/basin earthworks
    double target_elevation = 0;     // platform at its centroid / basin floor [m]
    std::vector<std::string> warnings;
};

/// Checks every structure against the DEM and the area of interest and each other; throws
/// StructureError naming the structure: outside the DEM, crossing the area-of-interest
/// boundary, overlapping another, bad polygon, nonsensical sizes.
void validate_structures(const StructureSet& s, const Raster& dem, const std::vector<Polygon>& aoi, double dp,
                         double support);

/// Cut and fill of platforms and basin floors on the DEM cells whose centres lie inside them.
std::vector<BuiltStructure> apply_terrain_edits(Raster& dem, const StructureSet& s);

/// Solid bodies (dams, basin walls) as boundary particles, body ids from `first_body` in the
/// order dams, basins. `original` is the DEM before the edits (wall heights refer to it),
/// `blocked` (per column) is set where a body stands. Returns one record per dam and basin.
std::vector<BuiltStructure> add_structure_bodies(ParticleSet& ps, const ColumnGrid& cols, const Raster& edited,
                                                 const Raster& original, const StructureSet& s, int first_body,
                                                 double rho0, double support, std::vector<std::uint8_t>& blocked);

}  // namespace debrisflow
