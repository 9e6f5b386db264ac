#pragma once
// A terrain scene as built: the DEM (as read and after the terrain edits), the area of
// interest, the release, the structures as built and the particle columns (the boundary
// particles themselves are built from them when a run needs them). The scenarios module builds it from a case file ([terrain], [release],
// [[check_dam]], [[platform]], [[basin]]); the monitors and reports read it.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/structures/structures.hpp"
#include "debrisflow/terrain/columns.hpp"
#include "debrisflow/terrain/polygon.hpp"
#include "debrisflow/terrain/raster.hpp"
#include "debrisflow/terrain/release.hpp"

namespace debrisflow {

/// A further surge of the event ([[surge]]): a release that starts at `start_s` (the first
/// release, [release], starts at 0).
struct Surge {
    std::string name;
    double start_s = 0;
    ReleaseSpec spec;
    ReleasePlan plan;
};

/// An inflow ([[inflow]]): a hydrograph Q(t) entering through an inlet line across the channel.
/// The fluid enters as a stream of slabs at a constant velocity u downstream: every dp / u a
/// slab enters the band one spacing wide just upstream of the line (its chord), with the volume
/// the hydrograph has delivered since the last (to one particle: the remainder carries over),
/// its particles in the lowest free places of the band (ground + dp, + 2 dp, ... in each column,
/// lowest first: the flow's cross-section fills as water would). The band holds them as a
/// piston (Solver::InletHold) until they cross the line.
struct Inflow {
    std::string name;
    Polyline line;                                 // map coordinates
    std::vector<std::array<double, 2>> hydrograph; // (t [s], Q [m3/s]), t increasing, Q >= 0
    double velocity_ms = 0;                        // of the stream, horizontal, downstream
    double depth_m = 0;                            // the stream's depth at the peak (given, it sets the velocity)
    std::array<double, 2> downstream{0, 0};        // unit horizontal normal of the line, towards lower ground
    std::vector<std::pair<std::size_t, std::uint32_t>> slots;  // (column index, layer >= 1), lowest first
    std::size_t max_particles = 0;                 // of the whole hydrograph (its ids are reserved)
    std::size_t min_slab = 1;                      // particles of the band's two lowest layers: the smallest slab

    double discharge_at(double t) const;           // linear between the points, 0 outside
    double volume_until(double t) const;           // integral of Q from the first time to t [m3]
    double volume() const { return hydrograph.empty() ? 0.0 : volume_until(hydrograph.back()[0]); }
    double peak() const;
    double slab_interval_s(double dp) const { return dp / velocity_ms; }
};

struct TerrainScene {
    std::string dem_path;
    Raster dem;      // as read, in the working CRS
    Raster edited;   // after platforms and basins
    std::vector<Polygon> aoi;
    ReleaseSpec release;
    StructureSet structures;
    ColumnGrid columns;
    ReleasePlan plan;
    std::vector<Surge> surges;  // further surges, in start order
    std::vector<Inflow> inflows;
    StackStats terrain;
    std::vector<BuiltStructure> built;  // edits and bodies, in input order of type
    std::vector<std::string> body_names;  // "terrain", then the solid bodies
    std::size_t boundary_particles = 0;   // terrain and bodies (built by the scenarios' build_particles())
    double support = 0, rho0 = 0;         // what the boundary particles are built with
    std::vector<std::string> warnings;
};

}  // namespace debrisflow
