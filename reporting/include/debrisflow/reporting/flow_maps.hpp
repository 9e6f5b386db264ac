#pragma once
// Maps of a run on a raster grid (the DEM's, or a chosen cell size): flow depth, maximum flow
// depth, maximum velocity, maximum impact pressure rho v^2, maximum v h, arrival time, final
// deposit depth, inundation and intensity classes.
//
// Depth from particles: each fluid particle is a column of volume V = m / rho0 standing on a
// dp x dp square (its share of the plan area), spread over the cells by overlap area (a uniform
// slab of particles on the lattice gives depth = thickness in every cell it covers, whatever the
// cell size). This footprint map is then smoothed with a 2-D Wendland C2 kernel of radius R
// (default the SPH kernel's support 2h, so the depth is the volume per plan area over at least
// one support, not one particle per cell),
//     W(r) = (1 - r/R)^4 (1 + 4 r/R),   r < R,
// each cell's volume spread over the map cells within R with the weights normalised over them:
// a uniform field stays uniform and no volume is lost or made; edges taper over R; a lone
// particle makes at most lone_particle_depth_m() (about 7 V / (pi R^2)). R = 0 (or R below a
// cell) leaves the footprint map. Velocities are volume-weighted the same way. Depths are
// vertical (tests/test_monitors.cpp).
#include <array>
#include <cmath>
#include <iosfwd>
#include <vector>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/reporting/monitor_spec.hpp"
#include "debrisflow/terrain/columns.hpp"
#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

/// Adds `value` spread over the cells that the side x side square centred on (x, y) overlaps,
/// each cell getting value * overlap / side^2 (the part outside the grid is lost).
void splat_square(std::vector<double>& cells, const Raster& grid, double x, double y, double side, double value);

/// Intensity class of one cell: 3 high, 2 medium, 1 low (h > the inundation depth), 0 none.
int intensity_class(double h, double vh, double inundation_depth, const IntensityRule& rule);

class FlowMaps {
public:
    /// `grid` fixes the geometry and CRS; its NaN cells are outside the area of interest;
    /// `support` (2h) is the smoothing radius where spec.smoothing_radius_m < 0.
    FlowMaps(const Raster& grid, double dp, double rho0, const MapSpec& spec, double support);

    /// One sample at time t of the fluid particles (simulation coordinates = map - origin).
    void sample(double t, const ParticleSet& ps, const LocalFrame& origin);

    const Raster& depth() const { return depth_; }  // at the last sample (the deposit at the end)
    const Raster& max_depth() const { return max_depth_; }
    const Raster& max_velocity() const { return max_speed_; }
    const Raster& max_pressure() const { return max_pressure_; }
    const Raster& max_vh() const { return max_vh_; }
    const Raster& arrival() const { return arrival_; }  // NaN where never inundated
    Raster inundation() const;  // 1 inundated, 0 not, NaN outside
    Raster intensity() const;   // classes 0..3, NaN outside
    /// Cell area inundated [m2], inside `zone` when given (cells whose centre lies in it).
    double inundated_area_m2(const Polygon* zone = nullptr) const;
    /// Area per intensity class 1..3 [m2] (index 0 unused).
    std::array<double, 4> intensity_area_m2() const;
    double deposit_volume_m3() const;
    /// Whether map point (x, y) lies over the area (a cell of the grid inside the area of
    /// interest): the debris the maps take; the rest has left the area (mass_off_the_area()).
    bool over_area(double x, double y) const;
    /// The fluid mass not over the area [kg] (simulation coordinates = map - origin).
    double mass_off_the_area(const ParticleSet& ps, const LocalFrame& origin) const;
    double max_deposit_depth_m() const;
    const MapSpec& spec() const { return spec_; }
    double smoothing_radius_m() const { return radius_; }
    /// Inundation polygons smaller than this are left out of the polygon files [m2].
    double min_polygon_area_m2() const { return spec_.min_polygon_area_m2 >= 0 ? spec_.min_polygon_area_m2 : M_PI * radius_ * radius_; }
    /// The largest depth one particle alone makes on the maps (7 V / (pi R^2), or dp with R = 0).
    double lone_particle_depth_m() const;

    void save(std::ostream& out) const;
    void load(std::istream& in);

private:
    // the saved state, in file order (const or not, like m)
    template <class Self> static auto fields(Self& m) {
        return std::array{&m.depth_, &m.max_depth_, &m.max_speed_, &m.max_pressure_, &m.max_vh_, &m.arrival_};
    }
    MapSpec spec_;
    double dp_, rho0_, radius_;
    Raster depth_, max_depth_, max_speed_, max_pressure_, max_vh_, arrival_;
    std::vector<double> vol_, speed_, speed2_;  // per-sample scratch
    struct Offset {
        int di, dj;  // cells east, north
        double w;
    };
    std::vector<Offset> kernel_;  // the smoothing kernel's cells (one: no smoothing)
    std::vector<double> smooth_vol_, smooth_speed_, smooth_speed2_;  // scratch
    void smooth();
};

}  // namespace debrisflow
