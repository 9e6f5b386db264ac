#pragma once
// A terrain scene as built: the DEM (as read and after the terrain edits), the area of
// interest, the release, the structures as built and the particle columns (the boundary
// particles themselves are built from them when a run needs them). The scenarios module builds it from a case file ([terrain], [release],
// [[check_dam]], [[platform]], [[basin]]); the monitors and reports read it.
#include <string>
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
    StackStats terrain;
    std::vector<BuiltStructure> built;  // edits and bodies, in input order of type
    std::vector<std::string> body_names;  // "terrain", then the solid bodies
    std::size_t boundary_particles = 0;   // terrain and bodies (built by the scenarios' build_particles())
    double support = 0, rho0 = 0;         // what the boundary particles are built with
    std::vector<std::string> warnings;
};

}  // namespace debrisflow
