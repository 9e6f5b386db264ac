#pragma once
// Release areas: fluid particles stacked in the terrain columns inside a polygon, from ground
// + dp upwards, a uniform depth or a total volume, or a depth per cell from a raster (each
// column takes the mean depth of the raster over its dp x dp square). The column counts are
// dithered (each column gets floor or ceil of its depth/dp so that the running total stays on
// target) so the realised volume N dp^3 equals the columns' volume to within one particle.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "debrisflow/terrain/columns.hpp"

namespace debrisflow {

struct ParticleSet;

struct ReleaseSpec {
    std::vector<Polygon> area;  // the release area; with a depth raster, an optional clip (empty: all of it)
    double depth = 0;   // uniform vertical depth [m], or
    double volume = 0;  // total volume [m3] (depth = volume / area), or
    std::shared_ptr<const Raster> depth_raster;  // a depth per cell [m] (NaN, 0: none), in the columns' CRS
    std::vector<Polygon> footprint;  // where the release lies, for maps and layers (the area, or a raster's cells)
};

/// The volume of a depth raster [m3] in cells whose centre lies inside `within` and inside
/// `clip` (either empty: no restriction): sum of depth x cell area.
double raster_volume(const Raster& depth, const std::vector<Polygon>& within, const std::vector<Polygon>& clip);

struct ReleasePlan {
    std::vector<std::uint32_t> count;  // fluid particles per column
    std::size_t particles = 0, columns = 0;
    double area_m2 = 0;           // columns x dp^2
    double depth_m = 0;           // the uniform depth asked for (or volume / area; a raster's: its mean over the columns)
    double requested_volume_m3 = 0;  // a raster's: its volume inside the area of interest
    double realised_volume_m3 = 0;  // particles x dp^3
    double max_height_m = 0;        // tallest column of debris
};

/// Plans the release on the columns; `blocked` marks columns taken by structures (a release
/// there is an error). Throws TerrainError if the polygon (or the raster) holds no column or the
/// release makes no particle (the message says what; the caller names the key).
ReleasePlan plan_release(const ColumnGrid& cols, const ReleaseSpec& spec, const std::vector<std::uint8_t>& blocked);

/// Adds the planned fluid particles at rest with hydrostatic density (p = rho0 |g| (top - z),
/// top = the column's debris surface) and gives the boundary particles under the debris the
/// same overburden pressure, so the release starts without a pressure shock.
void add_release_particles(ParticleSet& ps, const ColumnGrid& cols, const ReleasePlan& plan, double rho0,
                           double g, double sound_speed);

}  // namespace debrisflow
