// The bulk law at the bed ([basal_friction] law = "rheology", basal_friction_rheology.hpp,
// docs/model.md "Basal friction"): the law in simple shear by hand, and a cohesionless layer
// three particles deep on a uniform slope (data-samples/verification/bed_rheology_slope.toml)
// against the plug's closed form, a = g (sin(theta) - cos(theta) sin(phi)) (docs/analytic.md 7.2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "debrisflow/core/basal_friction_rheology.hpp"
#include "debrisflow/scenarios/case_file.hpp"
#include "test_support.hpp"

using namespace debrisflow;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0, kG = 9.81;


// The layer's mean velocity along the slope every `every` s.
std::vector<std::pair<double, double>> run_layer(double theta_deg, double end, double every) {
    const CaseDefinition c = load_case(test::sample("verification/bed_rheology_slope.toml"), {test::gravity_tilted(theta_deg)});
    const auto solver = test::make_solver(c);
    std::vector<std::pair<double, double>> u;
    double next = every;
    while (solver->time() < end - 1e-9) {
        solver->step();
        if (solver->time() < next) continue;
        next += every;
        u.emplace_back(solver->time(), test::mean_fluid_velocity_x(solver->particles()));
    }
    return u;
}
}  // namespace

TEST(BedRheology, TheBedStressIsTheBulkLawsAtTheSlipRate) {
    // Newtonian: mu u / d
    RheologyParams nw;
    nw.law = rheology_from_name("newtonian");
    nw.mu = 20.0;
    EXPECT_NEAR(bed_rheology::bed_shear_stress(nw, 1e30, 5e3, 1.0, 0.1), 200.0, 1e-9);
    // modified HBP: mu gd^n + (sigma sin(phi) + c cos(phi)) (1 - exp(-m gd)), gd = u / d
    RheologyParams mh;
    mh.law = rheology_from_name("modified_hbp");
    mh.mu = 0.02;
    mh.n = 1.05;
    mh.m = 100.0;
    mh.phi = 20.0 * kDeg;
    mh.c = 4000.0;
    const double gd = 0.5 / 0.2, sigma = 1e4;
    const double by_hand = 0.02 * std::pow(gd, 1.05) + (sigma * std::sin(mh.phi) + 4000.0 * std::cos(mh.phi)) * (1 - std::exp(-100.0 * gd));
    EXPECT_NEAR(bed_rheology::bed_shear_stress(mh, 1e30, sigma, 0.5, 0.2), by_hand, 1e-9 * by_hand);
    EXPECT_EQ(bed_rheology::bed_shear_stress(mh, 1e30, sigma, 0.0, 0.2), 0.0);  // no slip, no stress
}

TEST(BedRheology, AThinLayerSlidesAtTheCoulombRateAndHoldsBelowTheThreshold) {
    // 30 deg, phi = 20 deg: the plug's acceleration g (sin(theta) - cos(theta) sin(phi)) = 1.999 m/s2
    const double phi = 20 * kDeg;
    {
        const double theta = 30 * kDeg, a_ref = kG * (std::sin(theta) - std::cos(theta) * std::sin(phi));
        const auto u = run_layer(30, 1.0, 0.05);
        double n = 0, st = 0, su = 0, stt = 0, stu = 0;  // least squares over 0.25-1 s
        for (const auto& [t, v] : u)
            if (t >= 0.25) {
                n += 1; st += t; su += v; stt += t * t; stu += t * v;
            }
        const double a = (n * stu - st * su) / (n * stt - st * st);
        std::printf("bed law, 3 layers at 30 deg: %.3f m/s2 against %.3f (%+.1f%%)\n", a, a_ref, 100 * (a / a_ref - 1));
        EXPECT_NEAR(a, a_ref, 0.05 * a_ref);
    }
    {
        // 10 deg: below the threshold (18.9 deg) the bed holds: the layer does not accelerate
        // (from 1 to 3 s its mean speed stays within 1 cm/s and below the frictionless 1.7 m/s2 x 1 s
        // by far). The law's own creep for this depth is 1.3 mm/s (docs/analytic.md 7.2); the
        // creep measured is printed (docs/verification.md says how far above the law it is).
        const auto u = run_layer(10, 3.0, 0.25);
        double lo = 1e300, hi = -1e300;
        for (const auto& [t, v] : u)
            if (t >= 1.0 - 1e-9) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        std::printf("bed law, 3 layers at 10 deg: mean speed %.2f-%.2f mm/s from 1 to 3 s\n", 1e3 * lo, 1e3 * hi);
        EXPECT_LT(hi, 0.01);
        EXPECT_LT(hi - lo, 0.005);
    }
}

TEST(BedRheology, CaseFileKeys) {
    const std::string base = test::read_file(test::sample("verification/bed_rheology_slope.toml"));
    const CaseDefinition c = parse_case(base, "bed.toml");
    EXPECT_EQ(c.solver.basal.law, BasalFriction::Law::Rheology);
    EXPECT_EQ(c.solver.basal.bodies, std::vector<int>{0});
    std::string text = base;
    text.replace(text.rfind("law = \"rheology\""), 16, "law = \"rheology\"\nxi = 200.0");
    try {
        parse_case(text, "bed.toml");
        ADD_FAILURE() << "xi with the bulk law at the bed";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("basal_friction.xi"), std::string::npos) << e.what();
    }
}
