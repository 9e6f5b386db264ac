#pragma once
// Hydrostatic start: the density of fluid at rest from the weight of the fluid above it.
//
// The overburden is measured along the free-surface normal n of all fluid together, not along
// -g and not per fluid block: n is the lattice axis, among the non-periodic ones, along which
// gravity has its largest component (z for a layer on a periodic slope with tilted gravity,
// whatever the slope). Each particle of a column of lattice points along n carries the fluid
// above it in that column (gaps carry nothing):
//   p = rho0 |g_n| D,   D = dp (number of fluid particles above it in its column + 1/2),
// the pressure of an infinite layer at rest, rho0 g cos(theta) (H - z), on a slope of angle
// theta; it does not rise along the slope nor jump at a periodic wrap, and a block stacked on
// another loads it. The density follows through the Tait equation of state.
// Dynamic boundary particles within `reach` of fluid columns get the same law continued into
// the wall (D = the fluid above its height in the nearest loaded column beside or above it, plus its
// depth below that column's lowest particle), so the fluid does not first fall onto them.
#include <array>
#include <vector>

#include "debrisflow/core/domain.hpp"
#include "debrisflow/core/particles.hpp"

namespace debrisflow {

struct HydrostaticStart {
    std::array<double, 3> gravity{0, 0, -9.81};
    Domain domain;
    double dp = 0.0;
    double rho0 = 1000.0;
    double sound_speed = 0.0;
    double reach = 0.0;  ///< wall particles this close to a fluid column get its pressure [m]
};

/// The axis normal to the free surface (see above); -1 without gravity across a non-periodic axis.
int free_surface_axis(const std::array<double, 3>& gravity, const std::array<bool, 3>& periodic);

/// Sets the density of the fluid particles i with hydrostatic[i] != 0 from the overburden of all
/// fluid particles, and raises (never lowers) the density of boundary particles near them.
/// hydrostatic has one entry per particle of ps.
void set_hydrostatic_start(ParticleSet& ps, const std::vector<char>& hydrostatic, const HydrostaticStart& s);

}  // namespace debrisflow
