// Fluid at rest in a tank: hydrostatic pressure (p = rho0 g depth, within 3% away from the
// walls and the free surface), particles at rest, and the force on a side wall within 5% of
// 1/2 rho0 g h^2 w (docs/analytic.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "test_support.hpp"

using namespace debrisflow;

TEST(Hydrostatic, PressureVelocityAndWallForceAfterSettling) {
    for (const Integrator integrator : test::kIntegrators) {  // the figures under both integrators
        SCOPED_TRACE(test::name(integrator));
        const double dp = 0.02;
        CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", dp);
        c.solver.numerics.integrator = integrator;
        auto s = test::make_solver(c);
        const auto names = c.body_names();
        const std::size_t right = std::find(names.begin(), names.end(), "right_wall") - names.begin();
        // average the wall force over the last 0.2 s (acoustic noise of the weakly compressible fluid)
        double fx_sum = 0.0;
        int fx_n = 0;
        test::run_until(*s, 0.8, [&](const Solver& sv) {
            if (sv.time() > 0.6) {
                fx_sum += sv.body_forces()[right][0];
                ++fx_n;
            }
        });
        const auto& ps = s->particles();
        const double g = 9.81, rho0 = c.solver.rho0, h = c.solver.h();
        const test::TankState tank = test::tank_state(ps, dp);
        const double surface = tank.surface, umax = tank.max_speed;
        double worst = 0.0;
        int checked = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.kind[i] != Kind::Fluid) continue;
            const double depth = surface - ps.z[i];
            const bool away = ps.x[i] > 2 * h && ps.x[i] < 0.3 - 2 * h && ps.z[i] > 2 * h && depth > 2 * h;
            if (!away) continue;
            const double pa = rho0 * g * depth;
            worst = std::max(worst, std::abs(ps.p[i] - pa) / pa);
            ++checked;
        }
        const double depth = surface;  // the bottom wall is at z = 0
        const double f_exact = 0.5 * rho0 * g * depth * depth * 0.2;
        const double fx = fx_sum / fx_n;
        std::printf("hydrostatic (%s): %d particles checked, worst pressure error %.2f%%, max speed %.4f m/s; "
                    "wall force %.2f N vs 1/2 rho g h^2 w = %.2f N (h = %.4f m): %+.2f%%\n",
                    test::name(integrator).c_str(), checked, 100 * worst, umax, fx, f_exact, depth, 100 * (fx / f_exact - 1));
        // The density deviation the run reports (Solver::density_deviation_detail()) against the
        // Tait law inverted at each particle's depth, rho/rho0 - 1 = (1 + gamma g d / Cs^2)^(1/gamma) - 1:
        // the largest is the deepest particle's, compressed; the 99th percentile that of the
        // particles' own depths (sorted here, independently of the solver's selection).
        const DensityDeviation dev = s->density_deviation_detail();
        const double cs = c.solver.sound_speed, gamma = 7.0;
        auto tait = [&](double d) { return std::pow(1.0 + gamma * g * d / (cs * cs), 1.0 / gamma) - 1.0; };
        std::vector<double> expected;
        double deepest = 0.0;
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] == Kind::Fluid) {
                expected.push_back(tait(surface - ps.z[i]));
                deepest = std::max(deepest, surface - ps.z[i]);
            }
        std::sort(expected.begin(), expected.end());
        const double p99 = expected[static_cast<std::size_t>(std::ceil(0.99 * expected.size())) - 1];
        std::printf("  density deviation: largest %.5f (signed %+.5f at z = %.3f m) against the deepest particle's %.5f; "
                    "99th percentile %.5f against %.5f\n",
                    dev.largest, dev.at_largest, dev.where[2], tait(deepest), dev.p99, p99);
        EXPECT_GT(dev.at_largest, 0.0);  // compressed
        EXPECT_NEAR(dev.largest, std::abs(dev.at_largest), 1e-15);
        EXPECT_LT(dev.where[2], 2.0 * dp);  // at the bottom
        EXPECT_NEAR(dev.largest, tait(deepest), 0.05 * tait(deepest));
        EXPECT_NEAR(dev.p99, p99, 0.05 * p99);
        ASSERT_GT(checked, 20);
        EXPECT_LT(worst, 0.03);
        EXPECT_LT(umax, 0.01 * std::sqrt(g * 0.3));  // at rest: below 1% of the wave speed
        EXPECT_NEAR(fx, f_exact, 0.05 * f_exact);
    }
}
