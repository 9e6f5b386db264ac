#pragma once
// The bulk rheology at the bed, as a wall law (`[basal_friction] law = "rheology"`): the bed's
// shear stress on the flow is the rheology's own shear stress (docs/model.md §5-6, simple shear)
// at the shear rate of the fluid's slip over the bed's no-slip plane,
//   tau_b = mu_eff(gd_b, sigma_n) gd_b,   gd_b = |u_t| / d,
// u_t the fluid particle's velocity along the bed, d its distance from the no-slip plane (the
// centres of the bed's surface particles, docs/model.md §8.1) and sigma_n the normal stress on
// the bed (the pressure the yield of the Mohr-Coulomb laws takes). For the modified HBP law this
// is tau_b = mu gd_b^n + (sigma_n sin(phi) + c cos(phi)) (1 - exp(-m gd_b)): a layer sliding on a
// yielded base meets sigma_n sin(phi) + c cos(phi) whatever its depth in particles. It is the
// idea of a wall function (the stress at the wall from the first fluid point's velocity and
// distance; Launder & Spalding 1974, Comput. Methods Appl. Mech. Eng. 3:269, for turbulence),
// with the flow's own law in place of the log law: it does
// not need the velocity gradient through the flow's first layers, which a flow 1-3 particles
// deep cannot resolve. docs/model.md "Basal friction" says how the solver applies it.
#include "debrisflow/core/rheology.hpp"

namespace debrisflow::bed_rheology {

/// tau_b [Pa] for the normal stress sigma_n [Pa] on the bed, the slip speed [m/s] and the
/// distance [m] from the no-slip plane; mu_eff capped at mu_max as in the flow.
inline double bed_shear_stress(const RheologyParams& prm, double mu_max, double sigma_n, double speed, double distance) {
    if (!(speed > 0) || !(distance > 0)) return 0.0;
    const double gd = speed / distance;
    return mu_eff_capped(gd, sigma_n, prm, mu_max) * gd;
}

}  // namespace debrisflow::bed_rheology
