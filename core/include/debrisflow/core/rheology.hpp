#pragma once
// The rheology family, selected by name. Each law is a pure function in its own header
// (rheology_<law>.hpp); this header dispatches and applies the viscosity cap mu_max.
#include <algorithm>
#include <string>

#include "debrisflow/core/rheology_bingham.hpp"
#include "debrisflow/core/rheology_hbp.hpp"
#include "debrisflow/core/rheology_herschel_bulkley.hpp"
#include "debrisflow/core/rheology_modified_hbp.hpp"
#include "debrisflow/core/rheology_newtonian.hpp"
#include "debrisflow/core/rheology_params.hpp"

namespace debrisflow {

/// "newtonian", "bingham", "herschel_bulkley", "hbp", "modified_hbp"; throws std::invalid_argument.
Rheology rheology_from_name(const std::string& name);
std::string rheology_name(Rheology law);

/// Apparent viscosity of the law at strain-rate magnitude gd = sqrt(2 D:D) and pressure p.
inline double mu_eff(double gd, double p, const RheologyParams& prm) {
    switch (prm.law) {
        case Rheology::Newtonian: return newtonian::mu_eff(gd, p, prm);
        case Rheology::Bingham: return bingham::mu_eff(gd, p, prm);
        case Rheology::HerschelBulkley: return herschel_bulkley::mu_eff(gd, p, prm);
        case Rheology::HBP: return hbp::mu_eff(gd, p, prm);
        case Rheology::ModifiedHBP: return modified_hbp::mu_eff(gd, p, prm);
    }
    return prm.mu;
}

/// The rate-dependent part of mu_eff (mu gd^(n-1); mu for Newtonian and Bingham), without the
/// yield term. The shear stress of the yield term is bounded by tau_y whatever the strain rate, so
/// an explicit step cannot amplify it without bound: the solver's viscous time-step limit uses
/// this part (see docs/performance.md).
inline double rate_dependent_viscosity(double gd, const RheologyParams& prm) {
    switch (prm.law) {
        case Rheology::Newtonian:
        case Rheology::Bingham: return prm.mu;
        case Rheology::HerschelBulkley:
        case Rheology::HBP:
        case Rheology::ModifiedHBP: return hbp::power_term(gd, prm);
    }
    return prm.mu;
}

/// mu_eff bounded by mu_max (bi-viscosity regularisation); what the solver uses.
inline double mu_eff_capped(double gd, double p, const RheologyParams& prm, double mu_max) {
    return std::min(mu_eff(gd, p, prm), mu_max);
}

}  // namespace debrisflow
