#pragma once
// The rheology family, selected by name: the registry of laws (one entry per law, defined in
// the law's own header rheology_<law>.hpp as a pure function plus its RheologyLaw entry), the
// material parameters the laws take, and the cap mu_max. docs/model.md §6.
//
// Adding a law: its header with its equations and `law` entry, one line in rheology_laws()
// (rheology.cpp), its test (tests/test_rheology.cpp, where Rheology.NamesSelectLaws counts the
// laws), its line in docs/case-file.md and its subsection in docs/model.md §6.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "debrisflow/core/named_choice.hpp"
#include "debrisflow/core/rheology_law.hpp"
#include "debrisflow/core/rheology_params.hpp"

namespace debrisflow {

/// Every law, by name ("newtonian", "bingham", "herschel_bulkley", "hbp", "modified_hbp").
const ChoiceRegistry<Rheology>& rheology_laws();
/// Throws std::invalid_argument naming the known laws.
inline Rheology rheology_from_name(const std::string& name) { return rheology_laws().from_name(name); }
inline std::string rheology_name(Rheology law) { return law->name; }

/// A material parameter of the laws, as a case file's [material] table gives it.
struct RheologyParameter {
    const char* key;            // [material] key
    ParamUse LawParameters::*use;  // which laws take it
    double RheologyParams::*field;
    double lo, hi;              // accepted range, in the file's unit
    bool lo_open;               // lo itself excluded
    double default_value;       // when optional and absent (file unit)
    double to_si;               // file unit -> RheologyParams (e.g. deg -> rad)
    const char* unit;
    const char* doc;
};
/// mu, n, tau_y, m, phi_deg, c.
const std::vector<RheologyParameter>& rheology_parameters();

/// Apparent viscosity of the law at strain-rate magnitude gd = sqrt(2 D:D) and pressure p.
inline double mu_eff(double gd, double p, const RheologyParams& prm) { return prm.law->mu_eff(gd, p, prm); }

/// The rate-dependent part of mu_eff (mu gd^(n-1); mu for Newtonian and Bingham), without the
/// yield term. The shear stress of the yield term is bounded by tau_y whatever the strain rate, so
/// an explicit step cannot amplify it without bound: the solver's viscous time-step limit uses
/// this part (see docs/performance.md).
inline double rate_dependent_viscosity(double gd, const RheologyParams& prm) { return prm.law->rate_dependent(gd, prm); }

/// mu_eff bounded by mu_max (bi-viscosity regularisation); what the solver uses.
inline double mu_eff_capped(double gd, double p, const RheologyParams& prm, double mu_max) {
    return std::min(mu_eff(gd, p, prm), mu_max);
}

/// What the solver evaluates for every particle: mu_eff_capped() and
/// rate_dependent_viscosity() together, for one parameter set, through the law's evaluate():
/// the modified law's sin(phi) and c cos(phi) are computed once, and the power term once for
/// both results. Same values as the two functions (tested).
class ViscosityEvaluator {
public:
    struct Result {
        double mu_eff;          // capped at mu_max
        double rate_dependent;  // the rate-dependent part (not capped)
    };
    ViscosityEvaluator(const RheologyParams& prm, double mu_max)
        : prep_{prm, std::sin(prm.phi), prm.c * std::cos(prm.phi)}, mu_max_(mu_max) {}
    Result operator()(double gd, double p) const {
        const ViscosityValues v = prep_.prm.law->evaluate(gd, p, prep_);
        return {std::min(v.mu_eff, mu_max_), v.rate_dependent};
    }

private:
    PreparedRheology prep_;
    double mu_max_;
};

/// The tangent viscosity d tau / d gd of the law at strain rate gd and pressure p, tau = mu_eff gd
/// (mu_eff capped as the evaluator caps it): how the shear stress answers a small change of the
/// strain rate. At rest and in the regularisation's viscous range (m gd < 1) it is about mu_eff;
/// where the yield is reached it falls to the rate-dependent part (modified HBP: n mu gd^(n-1) +
/// tau_y m exp(-m gd)). The odd-even term's viscosity under the implicit viscous solve
/// (docs/model.md §9.6). A central difference over 0.1% of gd; below gd = 1e-6 1/s, tau(1e-6)/1e-6.
inline double tangent_viscosity(const ViscosityEvaluator& viscosity, double gd, double p) {
    constexpr double kFloor = 1e-6;
    if (gd < kFloor) return viscosity(kFloor, p).mu_eff;
    const double lo = 0.999 * gd, hi = 1.001 * gd;
    return (viscosity(hi, p).mu_eff * hi - viscosity(lo, p).mu_eff * lo) / (hi - lo);
}

}  // namespace debrisflow
