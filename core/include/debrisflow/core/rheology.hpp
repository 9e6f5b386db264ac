#pragma once
// The rheology family, selected by name. Each law is a pure function in its own header
// (rheology_<law>.hpp); this header dispatches and applies the viscosity cap mu_max.
#include <algorithm>
#include <cmath>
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

/// What the solver evaluates for every particle: mu_eff_capped() and
/// rate_dependent_viscosity() together, for one parameter set. The modified law's sin(phi) and
/// c cos(phi) are computed once, and the power term once for both results. Same values as the
/// two functions (tested).
class ViscosityEvaluator {
public:
    struct Result {
        double mu_eff;          // capped at mu_max
        double rate_dependent;  // the rate-dependent part (not capped)
    };
    ViscosityEvaluator(const RheologyParams& prm, double mu_max)
        : prm_(prm), mu_max_(mu_max), sin_phi_(std::sin(prm.phi)), c_cos_phi_(prm.c * std::cos(prm.phi)) {}
    Result operator()(double gd, double p) const {
        if (prm_.law != Rheology::ModifiedHBP && prm_.law != Rheology::HBP)
            return {mu_eff_capped(gd, p, prm_, mu_max_), rate_dependent_viscosity(gd, prm_)};
        const double rate = hbp::power_term(gd, prm_);
        const double tau_y = prm_.law == Rheology::HBP ? prm_.tau_y : modified_hbp::yield_stress(p, sin_phi_, c_cos_phi_);
        return {std::min(rate + hbp::yield_term(gd, tau_y, prm_.m), mu_max_), rate};
    }

private:
    RheologyParams prm_;
    double mu_max_, sin_phi_, c_cos_phi_;
};

}  // namespace debrisflow
