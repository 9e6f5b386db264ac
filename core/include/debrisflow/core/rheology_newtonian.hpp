#pragma once
// Newtonian fluid: tau = 2 mu D, mu_eff = mu. (Convention: see rheology_params.hpp.)
#include "debrisflow/core/rheology_params.hpp"

namespace debrisflow::newtonian {

inline double mu_eff(double /*gd*/, double /*p*/, const RheologyParams& prm) { return prm.mu; }

}  // namespace debrisflow::newtonian
