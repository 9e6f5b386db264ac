// Voellmy-type basal friction (basal_friction_voellmy.hpp, docs/model.md "Voellmy basal
// friction"): the law's closed forms, and a block on a uniform slope
// (data-samples/verification/voellmy_slope.toml) against the depth-averaged solution of the
// law (docs/analytic.md "Voellmy block"): from rest u(t) = u_t tanh(t / T) with
//   u_t = sqrt(xi h (sin(theta) - mu cos(theta))),  T = u_t / (g (sin(theta) - mu cos(theta))),
// and the bed carrying the weight along the slope less the block's acceleration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "debrisflow/core/basal_friction_voellmy.hpp"
#include "debrisflow/reporting/monitors.hpp"
#include "debrisflow/reporting/report.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/scenarios/run_case.hpp"
#include "test_support.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0, kG = 9.81;

}  // namespace

TEST(Voellmy, TheLawAndItsTerminalSpeed) {
    const voellmy::Params p{0.2, 200.0};
    // tau_b = mu sigma_n + rho g u^2 / xi, by hand: 0.2 x 1e4 + 2000 x 9.81 x 25 / 200
    EXPECT_NEAR(voellmy::bed_shear_stress(p, 1e4, 5.0, 2000.0, kG), 2000.0 + 2452.5, 1e-9);
    EXPECT_NEAR(voellmy::bed_shear_stress(p, -5.0, 0.0, 2000.0, kG), 0.0, 1e-12);  // tension: no friction
    // at the terminal speed the bed's stress on a layer h balances its weight along the slope
    const double theta = 30 * kDeg, h = 1.0, rho = 2000;
    const double u = voellmy::terminal_speed(p, h, theta);
    EXPECT_NEAR(u, std::sqrt(200.0 * (0.5 - 0.2 * std::cos(theta))), 1e-12);
    EXPECT_NEAR(voellmy::bed_shear_stress(p, rho * kG * h * std::cos(theta), u, rho, kG), rho * kG * h * std::sin(theta), 1e-6);
    EXPECT_EQ(voellmy::terminal_speed(p, h, 10 * kDeg), 0.0);  // tan(10 deg) < mu: no sliding
}

namespace {
// The block's mean velocity along the slope, of all of it and of its bottom layer (the
// particles within one spacing of the bed), and the bed's force along the slope, sampled
// every `every` s of a run of the sample case tilted by theta_deg.
struct BlockRun {
    std::vector<double> t, u_mean, u_base, f_bed;
    double mass = 0;
};
BlockRun run_block(double theta_deg, double end, double every) {
    const CaseDefinition c = load_case(test::sample("verification/voellmy_slope.toml"),
                                       {"numerics.dp=0.125", test::gravity_tilted(theta_deg)});
    const auto solver = test::make_solver(c);
    const double dp = c.solver.dp;
    BlockRun r;
    double next = every;
    while (solver->time() < end - 1e-9) {
        solver->step();
        if (solver->time() < next) continue;
        next += every;
        const ParticleSet& ps = solver->particles();
        double m = 0, mu = 0, mb = 0, mub = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.kind[i] != Kind::Fluid) continue;
            m += ps.mass[i];
            mu += ps.mass[i] * ps.vx[i];
            if (ps.z[i] < dp) {
                mb += ps.mass[i];
                mub += ps.mass[i] * ps.vx[i];
            }
        }
        r.mass = m;
        r.t.push_back(solver->time());
        r.u_mean.push_back(mu / m);
        r.u_base.push_back(mub / mb);
        r.f_bed.push_back(solver->body_forces().at(0)[0]);
    }
    return r;
}
}  // namespace

TEST(Voellmy, ABlockOnASlopeReachesTheTerminalSpeed) {
    const double theta = 30 * kDeg, mu = 0.2, xi = 200, h = 1.0, rho = 2000, visc = 1e4;
    const double drive = std::sin(theta) - mu * std::cos(theta);
    const double ut = std::sqrt(xi * h * drive), T = ut / (kG * drive);
    const BlockRun r = run_block(30, 6.0, 0.5);
    ASSERT_EQ(r.t.size(), 12u);
    // near the terminal speed the block, a Newtonian fluid, shears over its sliding base to the
    // depth-mean u_base + rho g sin(theta) h^2 / (3 mu) (0.33 m/s here)
    const double shear = rho * kG * std::sin(theta) * h * h / (3 * visc), end = ut * std::tanh(r.t.back() / T);
    EXPECT_NEAR(r.u_mean.back(), end + shear, 0.05 * end);
    for (std::size_t k = 0; k < r.t.size(); ++k) {
        const double exact = ut * std::tanh(r.t[k] / T);
        // compared once the block's shear profile has formed (its viscous time h^2 rho / mu = 0.2 s, x 5)
        if (r.t[k] < 1.0 - 1e-6) continue;
        // the base slides at u_t tanh(t / T) (its bottom layer, half a spacing up, adds 0.06 m/s)
        EXPECT_NEAR(r.u_base[k], exact, 0.05 * exact) << "t = " << r.t[k];
        // the bed carries the weight along the slope less the block's acceleration M du/dt
        const double f_exact = r.mass * (kG * std::sin(theta) - kG * drive / std::pow(std::cosh(r.t[k] / T), 2));
        EXPECT_NEAR(r.f_bed[k], f_exact, 0.05 * f_exact) << "t = " << r.t[k];
        std::printf("Voellmy block t = %.2f s: base %.3f m/s, mean %.3f m/s; u_t tanh(t/T) = %.3f m/s (base %+.1f%%); bed "
                    "force %.0f N vs %.0f N\n",
                    r.t[k], r.u_base[k], r.u_mean[k], exact, 100 * (r.u_base[k] / exact - 1), r.f_bed[k], f_exact);
    }
}

TEST(Voellmy, BelowTheThresholdTheBlockStaysAtRest) {
    // tan(10 deg) = 0.176 < mu = 0.2: the Coulomb part holds the base. The Newtonian block creeps
    // over it as a layer on a fixed bed would (depth-mean rho g sin(theta) h^2 / (3 mu) = 0.114 m/s
    // over a bed at z = 0; the traction, spread over the support above the bed, holds the layers
    // there too, so the block creeps somewhat slower), steadily: it does not accelerate
    const double theta = 10 * kDeg, rho = 2000, h = 1.0, visc = 1e4;
    const BlockRun r = run_block(10, 2.0, 0.25);
    const double creep = rho * kG * std::sin(theta) * h * h / (3 * visc);
    double first = 0;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
        std::printf("Voellmy block below the threshold t = %.2f s: base %.4f m/s, mean %.4f m/s (creep on a bed fixed at z = 0: %.4f)\n",
                    r.t[k], r.u_base[k], r.u_mean[k], creep);
        if (r.t[k] < 1.0 - 1e-6) continue;
        if (first == 0) first = r.u_mean[k];
        EXPECT_LT(std::abs(r.u_base[k]), 0.01) << "t = " << r.t[k];  // the base does not slide
        EXPECT_LT(r.u_mean[k], creep * 1.02) << "t = " << r.t[k];
        EXPECT_NEAR(r.u_mean[k], first, 0.01 * first) << "t = " << r.t[k];  // steady
    }
}

TEST(Voellmy, CaseFileKeysAndErrors) {
    const std::string base = test::read_file(test::sample("verification/voellmy_slope.toml"));
    auto message = [&](const std::string& from, const std::string& to) -> std::string {
        std::string text = base;
        text.replace(text.find(from), from.size(), to);
        try {
            parse_case(text, "voellmy.toml");
        } catch (const std::exception& e) {
            return e.what();
        }
        return "";
    };
    const CaseDefinition c = parse_case(base, "voellmy.toml");
    EXPECT_EQ(c.solver.basal.bodies, std::vector<int>{0});
    EXPECT_NEAR(c.solver.basal.voellmy.xi, 200.0, 1e-12);
    std::string m = message("bodies = [\"bed\"]", "bodies = [\"floor\"]");
    EXPECT_NE(m.find("basal_friction.bodies"), std::string::npos) << m;
    EXPECT_NE(m.find("bed"), std::string::npos) << m;
    m = message("law = \"voellmy\"", "law = \"coulomb\"");
    EXPECT_NE(m.find("basal_friction.law"), std::string::npos) << m;
    m = message("xi = 200.0", "xi = -1.0");
    EXPECT_NE(m.find("basal_friction.xi"), std::string::npos) << m;
    m = message("law = \"voellmy\"", "law = \"none\"");
    EXPECT_NE(m.find("only with law = \"voellmy\""), std::string::npos) << m;
}
