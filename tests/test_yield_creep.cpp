// A yield-stress layer below its threshold with the time step inside the explicit limit of the
// full apparent viscosity (`[numerics] viscous_limit = "apparent"`, docs/model.md §6.7): the
// periodic layer of data-samples/verification/bed_rheology_slope.toml (modified HBP, phi = 20
// deg, c = 0, m = 100 s; 3 particles deep at dp = 0.1 m) on the dynamic boundary's bed, tilted
// by 10 deg, against the regularised law's own creep, docs/analytic.md (24):
//   gd = -ln(1 - tan(theta)/sin(phi)) / m = 0.0072 1/s at every depth, u_law = gd H / 2,
// 1.09 mm/s for H = 0.3 m. Under the default limit the yield at rest is 50x stiffer than the step
// integrates stably and the same layer creeps at 2.3x the law (v_rms 2.9 mm/s, growing;
// docs/verification.md "Friction on terrain slopes"). The second test takes the default step and
// solves the shear stress implicitly instead (`viscous_integration = "implicit"`, §9.6).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "debrisflow/scenarios/case_file.hpp"
#include "test_support.hpp"

using namespace debrisflow;

namespace {

// The layer's mean velocity along the slope at 1, 1.5, ... 3 s, with the `numerics` overrides
// given, checked against the law's creep: below 1.5x it and not growing, its layers in order.
// lo, hi: the band of u / u_law; bed: the bed layer's velocity checked against the law's at its
// height above the no-slip plane on the floor's surface, gd dp / 2, within 20% (check_bed).
void expect_creep_at_the_laws_rate(const std::vector<std::string>& numerics, double lo = 0.0, double hi = 1.5,
                                   bool check_bed = false) {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    const double theta = 10.0, phi = 20.0, m = 100.0, H = 0.3;
    std::string text = test::read_file(test::sample("verification/bed_rheology_slope.toml"));
    const std::string bed = "[basal_friction]\nlaw = \"rheology\"\nbodies = [\"bed\"]\n";
    const auto at = text.find(bed);
    ASSERT_NE(at, std::string::npos);
    text.erase(at, bed.size());  // the bulk law meets the dynamic boundary's bed
    const CaseDefinition c =
        parse_case(text, test::sample("verification/bed_rheology_slope.toml"), [&] {
        std::vector<std::string> o{test::gravity_tilted(theta)};
        o.insert(o.end(), numerics.begin(), numerics.end());
        return o;
    }());
    const auto solver = test::make_solver(c);
    const double gd = -std::log(1.0 - std::tan(theta * kDeg) / std::sin(phi * kDeg)) / m;
    const double u_law = 0.5 * gd * H;
    std::vector<std::pair<double, double>> u;  // the layer's mean velocity along the slope
    double next = 1.0;
    while (solver->time() < 3.0 - 1e-9) {
        solver->step();
        if (solver->time() < next) continue;
        next += 0.5;
        u.emplace_back(solver->time(), test::mean_fluid_velocity_x(solver->particles()));
    }
    ASSERT_GE(u.size(), 4u);
    // by layer at the end (fluid rows at z = 0.05, 0.15, 0.25 m): the law's creep is a shear
    // rising from the bed, each layer faster than the one below (no odd-even zig-zag)
    double sum[3] = {}, count[3] = {};
    const auto& ps = solver->particles();
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const int k = static_cast<int>(std::floor(ps.z[i] / 0.1));
        if (ps.kind[i] != Kind::Fluid || k < 0 || k > 2) continue;
        sum[k] += ps.vx[i];
        count[k] += 1;
    }
    std::printf("by layer from the bed up: %.3f, %.3f, %.3f mm/s\n", 1e3 * sum[0] / count[0], 1e3 * sum[1] / count[1],
                1e3 * sum[2] / count[2]);
    EXPECT_LT(sum[0] / count[0], sum[1] / count[1]);
    EXPECT_LT(sum[1] / count[1], sum[2] / count[2]);
    if (check_bed) {
        EXPECT_NEAR(sum[0] / count[0], 0.5 * gd * 0.1, 0.2 * 0.5 * gd * 0.1) << "the bed layer slips";
    }
    for (const auto& [t, v] : u) std::printf("t = %.2f s: %.3f mm/s (the law's %.3f mm/s: %.2fx)\n", t, 1e3 * v, 1e3 * u_law, v / u_law);
    const ViscousSolveStats& vs = solver->viscous_solves();
    std::printf("%zu steps, dt %.3g s; %llu implicit solves, %.1f iterations each\n", solver->step_count(), solver->dt(),
                static_cast<unsigned long long>(vs.solves), vs.solves ? double(vs.iterations) / double(vs.solves) : 0.0);
    for (const auto& [t, v] : u) {
        EXPECT_LT(v, hi * u_law) << "t = " << t;
        EXPECT_GT(v, lo * u_law) << "t = " << t;  // it creeps down the slope, as the law does
        EXPECT_GT(v, 0.0) << "t = " << t;
    }
    EXPECT_LE(u.back().second, 1.05 * u[u.size() / 2].second) << "the creep grows";
    // at a steady creep the bed carries the layer's weight along the slope, by shear alone (its
    // normal is z): the fluid's force on it along x is m g_x (the implicit solve's share of the
    // bodies' forces comes from its own iterations)
    const double gx = c.solver.gravity[0], weight_x = solver->diagnostics().fluid_mass * gx;
    const double fx = solver->body_forces()[0][0];
    std::printf("bed force along the slope %.2f N against the weight's %.2f N\n", fx, weight_x);
    EXPECT_NEAR(fx, weight_x, 0.02 * weight_x);
    EXPECT_EQ(vs.unconverged, 0u);
}

}  // namespace

TEST(YieldCreep, InsideItsExplicitLimitALayerBelowTheThresholdCreepsAtTheLawsRate) {
    expect_creep_at_the_laws_rate({"numerics.viscous_limit=\"apparent\""});
}

// The same layer at the default step (the yield 50x stiffer than it integrates explicitly), the
// shear stress solved implicitly (docs/model.md §9.6).
TEST(YieldCreep, SolvedImplicitlyAtTheAcousticStepALayerBelowTheThresholdCreepsAtTheLawsRate) {
    expect_creep_at_the_laws_rate({"numerics.viscous_integration=\"implicit\""});
}

// The same with the walls taking the mirror image of the fluid's velocity in the viscous terms
// (`wall_velocity = "mirrored"`, docs/model.md §8.1b): the no-slip plane on the floor's surface,
// where the law's closed form has it. The bed layer no longer slips (0.84 mm/s at rest against
// the law's 0.36), and the layer creeps at the law's rate within 15% (2026-12-24: 0.96x, layers
// 0.377, 1.057, 1.713 mm/s; 3.0 BiCGSTAB iterations per solve).
TEST(YieldCreep, WithMirroredWallsALayerBelowTheThresholdCreepsAtTheLawsRateWithin15Percent) {
    expect_creep_at_the_laws_rate({"numerics.viscous_integration=\"implicit\"", "numerics.wall_velocity=\"mirrored\""}, 0.85,
                                  1.15, true);
}

// Above the threshold (30 deg) the same layer, its bulk law meeting the dynamic boundary's bed,
// slides as a plug on a yielded base at a = g (sin(theta) - cos(theta) sin(phi)) = 1.999 m/s2
// (docs/analytic.md 7.2): the implicit solve, mu_eff frozen at each stage, resists no more than the
// explicit step does. Least squares over 0.25-1 s; 5% as BedRheology's.
TEST(YieldCreep, AboveTheThresholdTheLayerSlidesAtTheCoulombRateExplicitOrImplicit) {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    const double theta = 30.0 * kDeg, phi = 20.0 * kDeg;
    const double a_ref = 9.81 * (std::sin(theta) - std::cos(theta) * std::sin(phi));
    std::string text = test::read_file(test::sample("verification/bed_rheology_slope.toml"));
    const std::string bed = "[basal_friction]\nlaw = \"rheology\"\nbodies = [\"bed\"]\n";
    const auto at = text.find(bed);
    ASSERT_NE(at, std::string::npos);
    text.erase(at, bed.size());
    for (const std::string scheme : {"explicit", "implicit", "implicit, mirrored walls"}) {
        SCOPED_TRACE(scheme);
        std::vector<std::string> o{test::gravity_tilted(30.0),
                                   std::string("numerics.viscous_integration=\"") + (scheme == "explicit" ? "explicit" : "implicit") + "\""};
        if (scheme != "explicit" && scheme != "implicit") o.push_back("numerics.wall_velocity=\"mirrored\"");
        const CaseDefinition c = parse_case(text, test::sample("verification/bed_rheology_slope.toml"), o);
        const auto solver = test::make_solver(c);
        double n = 0, st = 0, su = 0, stt = 0, stu = 0, next = 0.25;
        while (solver->time() < 1.0 - 1e-9) {
            solver->step();
            if (solver->time() < next) continue;
            next += 0.05;
            const double t = solver->time(), v = test::mean_fluid_velocity_x(solver->particles());
            n += 1; st += t; su += v; stt += t * t; stu += t * v;
        }
        const double a = (n * stu - st * su) / (n * stt - st * st);
        std::printf("%s: 3 layers at 30 deg on the dynamic boundary: %.3f m/s2 against %.3f (%+.1f%%)\n", scheme.c_str(), a, a_ref,
                    100 * (a / a_ref - 1));
        EXPECT_NEAR(a, a_ref, 0.05 * a_ref);
    }
}
