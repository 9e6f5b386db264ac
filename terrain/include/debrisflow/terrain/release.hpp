#pragma once
// Release areas: fluid particles stacked in the terrain columns inside a polygon, from ground
// + dp upwards, a uniform depth or a total volume. The column counts are dithered (each column
// gets floor or ceil of depth/dp so that the running total stays on target) so the realised
// volume N dp^3 equals the requested one to within one particle.
#include <array>
#include <cstdint>
#include <vector>

#include "debrisflow/terrain/columns.hpp"

namespace debrisflow {

struct ParticleSet;

struct ReleaseSpec {
    std::vector<Polygon> area;
    double depth = 0;   // uniform vertical depth [m], or
    double volume = 0;  // total volume [m3] (depth = volume / area)
};

struct ReleasePlan {
    std::vector<std::uint32_t> count;  // fluid particles per column
    std::size_t particles = 0, columns = 0;
    double area_m2 = 0;           // columns x dp^2
    double depth_m = 0;           // the uniform depth asked for (or volume / area)
    double requested_volume_m3 = 0;
    double realised_volume_m3 = 0;  // particles x dp^3
    double max_height_m = 0;        // tallest column of debris
};

/// Plans the release on the columns; `blocked` marks columns taken by structures (a release
/// there is an error). Throws TerrainError (message starts with "release:") if the polygon
/// holds no column.
ReleasePlan plan_release(const ColumnGrid& cols, const ReleaseSpec& spec, const std::vector<std::uint8_t>& blocked);

/// Adds the planned fluid particles at rest with hydrostatic density (p = rho0 |g| (top - z),
/// top = the column's debris surface) and gives the boundary particles under the debris the
/// same overburden pressure, so the release starts without a pressure shock.
void add_release_particles(ParticleSet& ps, const ColumnGrid& cols, const ReleasePlan& plan, double rho0,
                           double g, double sound_speed);

}  // namespace debrisflow
