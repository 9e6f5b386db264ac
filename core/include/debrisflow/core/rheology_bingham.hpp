#pragma once
// Bingham plastic: Bingham (1922), "Fluidity and Plasticity"; in the paper's notation
//   mu_eff = mu + tau_y / gd   (gd = sqrt(2 D:D); see rheology_params.hpp for the factor 2).
// It diverges as gd -> 0; the solver regularises it by the cap mu_max (bi-viscosity model,
// O'Donovan & Tanner 1984), applied to every law in rheology.hpp.
#include <limits>

#include "debrisflow/core/rheology_params.hpp"

namespace debrisflow::bingham {

inline double mu_eff(double gd, double /*p*/, const RheologyParams& prm) {
    if (gd <= 0.0) return std::numeric_limits<double>::infinity();
    return prm.mu + prm.tau_y / gd;
}

}  // namespace debrisflow::bingham
