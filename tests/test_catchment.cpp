// A run on the synthetic catchment: debris released in the steep upper channel (30 deg) moves
// downhill, conserving its mass, and no faster than frictionless sliding allows.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

using namespace debrisflow;

TEST(Catchment, DebrisMovesDownhill) {
    // the sample's release and material, on the upper channel only (a smaller area, 4 s)
    const std::string text = R"(
[terrain]
dem = "catchment.tif"
aoi = [600000, 5100110, 600260, 5100190]
[release]
file = "release.geojson"
depth = 3.0
[material]
rho0 = 2000.0
rheology = "modified_hbp"
mu = 97.0
n = 1.05
m = 0.15
phi_deg = 20.0
c = 4000.0
[numerics]
dp = 1.0
dt_max = 0.02
[output]
end_time = 4.0
)";
    const CaseDefinition c = parse_case(text, test::sample("catchment/inline.toml"));
    auto solver = test::make_solver(c);
    auto centre = [&]() {
        const ParticleSet& ps = solver->particles();
        double m = 0, x = 0, z = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] == Kind::Fluid) {
                m += ps.mass[i];
                x += ps.mass[i] * ps.x[i];
                z += ps.mass[i] * ps.z[i];
            }
        return std::array<double, 3>{m, x / m, z / m};
    };
    const auto start = centre();
    test::run_until(*solver, 4.0);
    const auto end = centre();
    const double dx = end[1] - start[1], dz = end[2] - start[2], t = solver->time();
    std::printf("centre of mass moved %.2f m along x, %.2f m down in %.2f s\n", dx, -dz, t);
    // downhill: along +x and down, along the 30 deg channel (dz/dx = -tan 30 within 20%)
    EXPECT_GT(dx, 1.0);
    EXPECT_NEAR(-dz / dx, std::tan(30.0 * M_PI / 180.0), 0.2 * std::tan(30.0 * M_PI / 180.0));
    // frictionless sliding bound: s <= g sin(30) t^2 / 2 along the slope
    EXPECT_LT(std::hypot(dx, dz), 0.5 * 9.81 * 0.5 * t * t);
    EXPECT_NEAR(end[0], start[0], 1e-9 * start[0]);  // mass: nothing left the area yet
}

TEST(Catchment, UnderTheLeapfrogAFrontRammingADamAtHighMachStaysStable) {
    // one_dam.toml with a 6 m release at dp = 1.5 m: the front reaches Dam2 at Mach 0.6-0.7 and
    // the debris there compresses by 50-55% (under either integrator). Under the leapfrog
    // (docs/model.md §9.5) the run stays stable to 15 s (it went unstable at 13.9 s before the
    // leapfrog's step took the local speed of sound, (33a)) and keeps its mass with the outflow.
    const CaseDefinition c = load_case(test::sample("catchment/one_dam.toml"),
                                       {"release.depth=6.0", "numerics.dp=1.5", "numerics.integrator=\"leapfrog\"",
                                        "output.end_time=15.0"});
    auto s = test::make_solver(c);
    const double m0 = s->diagnostics().fluid_mass;
    double deviation = 0, mach = 0;
    test::run_until(*s, 15.0, [&](const Solver& sv) {
        deviation = std::max(deviation, sv.density_deviation());
        mach = std::max(mach, sv.mach());
    });
    std::printf("leapfrog, dam impact at dp 1.5 m: stable to t = %.2f s after %zu steps; largest Mach %.2f, density "
                "deviation %.1f%%\n",
                s->time(), s->step_count(), mach, 100 * deviation);
    EXPECT_GT(deviation, 0.3);  // the violent case it is meant to be
    EXPECT_GT(mach, 0.5);
    EXPECT_NEAR(s->diagnostics().fluid_mass + s->outflow_mass(), m0, 1e-9 * m0);
}
