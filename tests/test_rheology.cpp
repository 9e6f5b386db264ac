// Rheology laws as pure functions: simple shear gives the rheometer form, eq. 13 reduces to
// Newtonian / Bingham / HBP as docs/model.md states, and tension carries no friction (p+ = max(0,p)).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "debrisflow/core/rheology.hpp"
#include "debrisflow/core/rheology_bingham.hpp"
#include "debrisflow/core/rheology_hbp.hpp"
#include "debrisflow/core/rheology_herschel_bulkley.hpp"
#include "debrisflow/core/rheology_modified_hbp.hpp"
#include "debrisflow/core/rheology_newtonian.hpp"
#include "debrisflow/core/strain_rate.hpp"

using namespace debrisflow;

namespace {

// Shear stress tau_xy the solver computes for simple shear u = (rate * y, 0, 0).
double simple_shear_stress(double rate, double p, const RheologyParams& prm, double* sqrt_j2 = nullptr) {
    const double L[9] = {0, rate, 0, 0, 0, 0, 0, 0, 0};
    const SymTensor d = deviatoric_strain_rate(L);
    const double gd = strain_rate_magnitude(d);
    const double mu = mu_eff(gd, p, prm);
    const double txy = 2.0 * mu * d.xy;
    if (sqrt_j2) {
        const double t[6] = {2 * mu * d.xx, 2 * mu * d.yy, 2 * mu * d.zz, txy, 2 * mu * d.xz, 2 * mu * d.yz};
        *sqrt_j2 = std::sqrt(0.5 * (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) + t[3] * t[3] + t[4] * t[4] + t[5] * t[5]);
    }
    return txy;
}

RheologyParams params(Rheology law, double mu, double n, double tau_y, double m, double phi_deg = 0, double c = 0) {
    RheologyParams p;
    p.law = law;
    p.mu = mu;
    p.n = n;
    p.tau_y = tau_y;
    p.m = m;
    p.phi = phi_deg * M_PI / 180.0;
    p.c = c;
    return p;
}

}  // namespace

TEST(Rheology, SimpleShearGivesTheRheometerLawForHBP) {
    // tau_xy = mu gd^n + tau_y (1 - exp(-m gd)), the textbook form, for several n and rates
    // (tolerance 1e-6: the strain-rate tensor is stored in single precision, as in the solver)
    for (double n : {0.6, 1.0, 1.05, 1.4})
        for (double rate : {0.01, 0.3, 2.0, 25.0}) {
            const auto prm = params(&hbp::law, 0.8, n, 150.0, 7.0);
            const double expected = 0.8 * std::pow(rate, n) + 150.0 * (1.0 - std::exp(-7.0 * rate));
            double j2;
            EXPECT_NEAR(simple_shear_stress(rate, 0.0, prm, &j2), expected, 1e-6 * expected) << "n=" << n << " rate=" << rate;
            EXPECT_NEAR(j2, expected, 1e-6 * expected);  // sqrt(J2) equals the shear stress
        }
}

TEST(Rheology, MohrCoulombYieldReadsSqrtJ2EqualsTauY) {
    // Modified HBP at a large rate (exp term gone, mu -> 0): sqrt(J2) = p sin(phi) + c cos(phi)
    const auto prm = params(&modified_hbp::law, 0.0, 1.0, 0.0, 1000.0, 35.0, 4000.0);
    const double p = 12000.0;
    double j2;
    simple_shear_stress(5.0, p, prm, &j2);
    EXPECT_NEAR(j2, p * std::sin(prm.phi) + 4000.0 * std::cos(prm.phi), 1e-6);
}

TEST(Rheology, ModifiedHBPReducesToNewtonian) {
    // c = phi = m = 0, n = 1: Newtonian for any pressure
    const auto mod = params(&modified_hbp::law, 97.0, 1.0, 0.0, 0.0, 0.0, 0.0);
    for (double gd : {1e-3, 0.5, 40.0})
        for (double p : {-500.0, 0.0, 3e4}) EXPECT_NEAR(mu_eff(gd, p, mod), 97.0, 1e-12);
}

TEST(Rheology, ModifiedHBPWithCohesionOnlyIsHBPAndTendsToBingham) {
    // phi = 0, c > 0: the HBP law with tau_y = c; for large m it tends to Bingham mu + tau_y/gd
    const double c = 4000.0;
    for (double gd : {0.05, 1.0, 10.0}) {
        const auto mod = params(&modified_hbp::law, 2.0, 1.0, 0.0, 0.15, 0.0, c);
        const auto hbp = params(&hbp::law, 2.0, 1.0, c, 0.15);
        EXPECT_NEAR(mu_eff(gd, 1234.0, mod), mu_eff(gd, 1234.0, hbp), 1e-9 * mu_eff(gd, 0, hbp));
        const auto big_m = params(&modified_hbp::law, 2.0, 1.0, 0.0, 1e6, 0.0, c);
        const auto bingham = params(&bingham::law, 2.0, 1.0, c, 0.0);
        EXPECT_NEAR(mu_eff(gd, 0.0, big_m), mu_eff(gd, 0.0, bingham), 1e-9 * mu_eff(gd, 0.0, bingham));
    }
}

TEST(Rheology, NegativePressureCarriesNoFriction) {
    // p+ = max(0, p): in tension only cohesion remains
    const auto prm = params(&modified_hbp::law, 0.02, 1.05, 0.0, 100.0, 35.0, 50.0);
    EXPECT_NEAR(modified_hbp::yield_stress(-2000.0, prm), 50.0 * std::cos(prm.phi), 1e-12);
    EXPECT_NEAR(modified_hbp::yield_stress(1000.0, prm), 1000.0 * std::sin(prm.phi) + 50.0 * std::cos(prm.phi), 1e-9);
    EXPECT_NEAR(mu_eff(3.0, -2000.0, prm), mu_eff(3.0, 0.0, prm), 1e-12);
}

TEST(Rheology, HBPLimitsAtRestAreFinite) {
    // (1 - exp(-m gd))/gd -> m: mu_eff(0) = mu + tau_y m for n = 1
    const auto prm = params(&hbp::law, 1.0, 1.0, 20.0, 100.0);
    EXPECT_NEAR(mu_eff(0.0, 0.0, prm), 1.0 + 20.0 * 100.0, 1e-9);
    EXPECT_NEAR(mu_eff(1e-12, 0.0, prm), 1.0 + 20.0 * 100.0, 1e-6);
    EXPECT_TRUE(std::isinf(mu_eff(0.0, 0.0, params(&bingham::law, 1.0, 1.0, 20.0, 0.0))));
    EXPECT_NEAR(mu_eff_capped(0.0, 0.0, params(&bingham::law, 1.0, 1.0, 20.0, 0.0), 500.0), 500.0, 1e-12);
}

TEST(Rheology, HerschelBulkleyPowerLaw) {
    const auto prm = params(&herschel_bulkley::law, 3.0, 0.5, 10.0, 0.0);
    EXPECT_NEAR(simple_shear_stress(4.0, 0.0, prm), 3.0 * 2.0 + 10.0, 1e-9);
}

TEST(Rheology, NamesSelectLaws) {
    EXPECT_EQ(rheology_from_name("modified_hbp"), &modified_hbp::law);
    EXPECT_EQ(rheology_from_name("herschel_bulkley"), &herschel_bulkley::law);
    EXPECT_EQ(rheology_name(&hbp::law), "hbp");
    EXPECT_THROW(rheology_from_name("HBP2"), std::invalid_argument);
    EXPECT_EQ(rheology_laws().names().size(), 5u);
    EXPECT_EQ(RheologyParams{}.law, &newtonian::law);
}

// The solver's per-particle evaluator gives what the pure functions give, for every law
// (field-case and sand-flume parameters, rest, tension and high strain rates).
TEST(Rheology, EvaluatorMatchesThePureFunctions) {
    const RheologyParams laws[] = {
        params(&newtonian::law, 1e-3, 1.0, 0.0, 0.0),
        params(&bingham::law, 1.0, 1.0, 20.0, 0.0),
        params(&herschel_bulkley::law, 3.0, 0.5, 10.0, 0.0),
        params(&hbp::law, 97.0, 1.05, 360.0, 0.15),
        params(&modified_hbp::law, 0.02, 1.05, 0.0, 100.0, 35.0, 0.0),
        params(&modified_hbp::law, 97.0, 1.05, 0.0, 0.15, 20.0, 4000.0),
    };
    const double mu_max = 1e4;
    for (const auto& prm : laws) {
        const ViscosityEvaluator eval(prm, mu_max);
        for (double gd : {0.0, 1e-9, 1e-3, 0.5, 7.0, 300.0})
            for (double p : {-2000.0, 0.0, 150.0, 4.0e4}) {
                const auto v = eval(gd, p);
                const double mu = mu_eff_capped(gd, p, prm, mu_max), rate = rate_dependent_viscosity(gd, prm);
                EXPECT_NEAR(v.mu_eff, mu, 1e-12 * mu) << rheology_name(prm.law) << " gd " << gd << " p " << p;
                if (std::isinf(rate)) EXPECT_TRUE(std::isinf(v.rate_dependent));
                else EXPECT_NEAR(v.rate_dependent, rate, 1e-12 * rate) << rheology_name(prm.law) << " gd " << gd;
            }
    }
}

// The tangent viscosity d tau / d gd (the odd-even term's under the implicit solve) against the
// modified law's derivative by hand: tau = mu gd^n + tau_y (1 - exp(-m gd)), so
// d tau / d gd = n mu gd^(n-1) + tau_y m exp(-m gd), tau_y = max(0, p) sin(phi) + c cos(phi):
// about tau_y m at rest, the power term alone once the yield is reached.
TEST(Rheology, TangentViscosityIsTheDerivativeOfTheStress) {
    const double mu = 0.02, n = 1.05, m = 100.0, phi = 35.0 * M_PI / 180.0, c = 50.0;
    const auto prm = params(&modified_hbp::law, mu, n, 0.0, m, 35.0, c);
    const ViscosityEvaluator eval(prm, std::numeric_limits<double>::infinity());
    for (double gd : {1e-4, 3e-3, 0.01, 0.05, 2.0, 40.0})
        for (double p : {0.0, 1.2e4}) {
            const double tau_y = p * std::sin(phi) + c * std::cos(phi);
            const double by_hand = n * mu * std::pow(gd, n - 1) + tau_y * m * std::exp(-m * gd);
            EXPECT_NEAR(tangent_viscosity(eval, gd, p), by_hand, 1e-5 * by_hand) << "gd " << gd << " p " << p;
        }
    // at rest: tau_y m (the limit of the yield part's secant and tangent alike), plus mu gd^(n-1) at 1e-6 1/s
    const double tau_y = 1.2e4 * std::sin(phi) + c * std::cos(phi);
    EXPECT_NEAR(tangent_viscosity(eval, 0.0, 1.2e4), tau_y * m, 1e-3 * tau_y * m);
    // yielded (m gd = 4000): the yield part has no tangent left
    EXPECT_NEAR(tangent_viscosity(eval, 40.0, 1.2e4), n * mu * std::pow(40.0, n - 1), 1e-4);
}
