#pragma once
// The particle lattice on terrain: vertical columns on the horizontal lattice
// X = (i + 1/2) dp, Y = (j + 1/2) dp in map coordinates. The lattice depends only on dp, so
// every scenario on the same DEM and dp has the same columns, and a structure with the same
// geometry gets the same particles in every scenario. Each column knows its ground elevation
// (bilinear from the DEM at the column centre); terrain, structures and release stack their
// particles in the column at ground + k dp.
//
// Simulation coordinates are map coordinates minus a local origin (frame): UTM coordinates
// (~1e6 m) in single precision would lose the centimetres.
#include <cmath>
#include <cstdint>
#include <vector>

#include "debrisflow/terrain/polygon.hpp"
#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

struct ParticleSet;

struct LocalFrame {
    double ox = 0, oy = 0, oz = 0;  // simulation = map - origin [m]
};

struct ColumnGrid {
    double dp = 1;
    long long i0 = 0, j0 = 0;  // global lattice index of column (0, 0)
    int ni = 0, nj = 0;
    LocalFrame frame;
    std::vector<double> ground;     // map elevation per column; NaN outside the area of interest
    std::vector<double> cos_slope;  // cosine of the ground slope per column

    std::size_t index(int a, int b) const { return static_cast<std::size_t>(b) * ni + a; }
    bool inside(int a, int b) const { return std::isfinite(ground[index(a, b)]); }
    double map_x(int a) const { return (static_cast<double>(i0 + a) + 0.5) * dp; }
    double map_y(int b) const { return (static_cast<double>(j0 + b) + 0.5) * dp; }
    /// Column holding map point (x, y); false outside the grid.
    bool column_of(double x, double y, int& a, int& b) const;
    std::size_t active_columns() const;
};

/// Throws TerrainError, naming both extents, when the area of interest reaches beyond the DEM
/// (with a hint when its coordinates look like longitude/latitude on a DEM in metres).
void require_inside_dem(const Raster& dem, const std::vector<Polygon>& aoi);

/// The ground elevations a DEM may hold inside the area of interest [m]: below the Dead Sea's
/// shore (-430 m) and above Everest (8,849 m) lies an undeclared nodata value (-9999, -32767).
constexpr double kLowestGround = -500.0, kHighestGround = 9000.0;

/// Columns of the area of interest (the union of `aoi`) over a DEM in the same CRS. Throws
/// TerrainError if the area reaches beyond the DEM, holds a nodata cell (naming the cell) or an
/// elevation outside [kLowestGround, kHighestGround] (an undeclared nodata value).
ColumnGrid make_columns(const Raster& dem, const std::vector<Polygon>& aoi, double dp);

/// Vertical layers below the surface in a column with the given slope cosine, so the layers
/// cover the kernel support measured normal to the ground.
int terrain_layers(double support, double dp, double cos_slope);

struct StackStats {
    std::size_t particles = 0;
    int min_layers = 0, max_layers = 0;
};

/// Layers a column needs so that its lowest particle lies at most one spacing above the lowest
/// ground within the kernel support around it (horizontally): where the ground steps down by
/// more than terrain_layers() covers
/// (a basin's excavated pit, a cut, a cliff in the DEM), the columns above the step close its
/// face, or the fluid below would flow out under them.
int cliff_layers(const ColumnGrid& cols, int a, int b, double support);

/// Boundary particles of the terrain: per column the surface particle at ground level and
/// max(terrain_layers(), cliff_layers()) - 1 below it, every dp, all with body id `body`.
StackStats add_terrain_particles(ParticleSet& ps, const ColumnGrid& cols, double support, double rho0,
                                 std::uint16_t body);

}  // namespace debrisflow
