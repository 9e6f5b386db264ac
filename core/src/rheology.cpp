#include "debrisflow/core/rheology.hpp"

#include "debrisflow/core/rheology_bingham.hpp"
#include "debrisflow/core/rheology_hbp.hpp"
#include "debrisflow/core/rheology_herschel_bulkley.hpp"
#include "debrisflow/core/rheology_modified_hbp.hpp"
#include "debrisflow/core/rheology_newtonian.hpp"

namespace debrisflow {

Rheology default_rheology() { return &newtonian::law; }

const ChoiceRegistry<Rheology>& rheology_laws() {
    static const ChoiceRegistry<Rheology> laws = [] {
        std::vector<NamedChoice<Rheology>> v;
        for (Rheology law : {&newtonian::law, &bingham::law, &herschel_bulkley::law, &hbp::law, &modified_hbp::law})
            v.push_back({law->name, law, law->doc});
        return ChoiceRegistry<Rheology>("rheology", v);
    }();
    return laws;
}

const std::vector<RheologyParameter>& rheology_parameters() {
    constexpr double kMax = 1e9, kDeg = M_PI / 180.0;
    static const std::vector<RheologyParameter> p = {
        {"mu", &LawParameters::mu, &RheologyParams::mu, 0.0, kMax, false, 0.0, 1.0, "Pa s^n",
         "viscosity (Newtonian, Bingham) or consistency K (power-law laws)"},
        {"n", &LawParameters::n, &RheologyParams::n, 0.05, 5.0, false, 1.0, 1.0, "", "flow index (1: Newtonian)"},
        {"tau_y", &LawParameters::tau_y, &RheologyParams::tau_y, 0.0, kMax, false, 0.0, 1.0, "Pa", "constant yield stress"},
        {"m", &LawParameters::m, &RheologyParams::m, 0.0, kMax, true, 0.0, 1.0, "s",
         "Papanastasiou exponent (> 0: at 0 the yield term (1 - exp(-m gd)) vanishes)"},
        {"phi_deg", &LawParameters::phi, &RheologyParams::phi, 0.0, 89.999, false, 0.0, kDeg, "deg",
         "friction angle of the Mohr-Coulomb yield stress"},
        {"c", &LawParameters::c, &RheologyParams::c, 0.0, kMax, false, 0.0, 1.0, "Pa", "cohesion of the Mohr-Coulomb yield stress"},
    };
    return p;
}

}  // namespace debrisflow
