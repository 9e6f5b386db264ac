// Hydrostatic start (hydrostatic_start.hpp, docs/model.md §8.5) against the overburden of a
// layer at rest, p = rho0 |g_n| depth along the free-surface normal: on a periodic slope under
// tilted gravity (rho0 g cos(theta) (H - z), the same along the slope and across the wrap),
// for stacked boxes (one surface for all fluid) and for the wall under a layer.
#include <gtest/gtest.h>

#include <cmath>

#include "debrisflow/core/equation_of_state_tait.hpp"
#include "debrisflow/core/hydrostatic_start.hpp"
#include "debrisflow/core/particle_builder.hpp"

using namespace debrisflow;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Pressure from the (float) density: its rounding is 6e-8 rho0 Cs^2 = 0.024 Pa at Cs 20 m/s.
double pressure_of(const ParticleSet& ps, std::size_t i, const HydrostaticStart& s) {
    return tait::pressure(ps.rho[i], tait::Params{s.rho0, s.sound_speed});
}

}  // namespace

TEST(HydrostaticStart, FreeSurfaceAxisIsTheNonPeriodicAxisWithMostGravity) {
    const double g = 9.81, theta = 60 * kPi / 180;  // steeper than 45 deg: x carries more gravity
    EXPECT_EQ(free_surface_axis({g * std::sin(theta), 0, -g * std::cos(theta)}, {true, true, false}), 2);
    EXPECT_EQ(free_surface_axis({g * std::sin(theta), 0, -g * std::cos(theta)}, {false, false, false}), 0);
    EXPECT_EQ(free_surface_axis({0, 0, -g}, {false, false, false}), 2);
    EXPECT_EQ(free_surface_axis({0, 0, -g}, {false, false, true}), -1);
}

TEST(HydrostaticStart, LayerOnAPeriodicSlopeCarriesItsOverburdenNormalToTheBed) {
    const double dp = 0.01, H = 0.12, L = 0.3, g = 9.81;
    for (double deg : {10.0, 30.0, 60.0}) {
        const double theta = deg * kPi / 180;
        HydrostaticStart s;
        s.gravity = {g * std::sin(theta), 0.0, -g * std::cos(theta)};
        s.domain.lo = {0, 0, -0.05};
        s.domain.hi = {L, 0.1, 0.3};
        s.domain.periodic = {true, true, false};
        s.dp = dp;
        s.rho0 = 1500.0;
        s.sound_speed = 20.0;
        s.reach = 2 * 1.73 * dp;
        ParticleBuilder b(dp, s.rho0);
        b.add_boundary(Box{{0, 0, -0.04}, {L, 0.1, 0.0}}, 0);
        b.add_fluid(Box{{0, 0, 0}, {L, 0.1, H}}, {0, 0, 0});
        ParticleSet ps = b.take();
        std::vector<char> hydro(ps.size());
        for (std::size_t i = 0; i < ps.size(); ++i) hydro[i] = ps.kind[i] == Kind::Fluid;
        set_hydrostatic_start(ps, hydro, s);
        // every fluid particle and every wall particle within the reach below the bed
        const double tol = 0.05;  // Pa: the float density's rounding (above), p up to 2,000 Pa
        double worst_fluid = 0, worst_wall = 0;
        int walls = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            const double exact = s.rho0 * g * std::cos(theta) * (H - ps.z[i]);
            const double err = std::abs(pressure_of(ps, i, s) - exact);
            if (ps.kind[i] == Kind::Fluid) worst_fluid = std::max(worst_fluid, err);
            else if (-ps.z[i] < s.reach) { worst_wall = std::max(worst_wall, err); ++walls; }
        }
        std::printf("slope %.0f deg: worst fluid pressure error %.4f Pa, wall %.4f Pa (%d wall particles)\n", deg,
                    worst_fluid, worst_wall, walls);
        EXPECT_LT(worst_fluid, tol) << deg;
        EXPECT_LT(worst_wall, tol) << deg;
        EXPECT_EQ(walls, 30 * 10 * 3);  // three wall layers lie within 2h = 3.46 dp of the bed
    }
}

TEST(HydrostaticStart, StackedBoxesShareOneFreeSurfaceAndGapsCarryNothing) {
    const double dp = 0.02, g = 9.81;
    HydrostaticStart s;
    s.gravity = {0, 0, -g};
    s.domain.lo = {0, 0, 0};
    s.domain.hi = {0.2, 0.2, 1.0};
    s.dp = dp;
    s.rho0 = 1000.0;
    s.sound_speed = 30.0;
    ParticleBuilder b(dp, s.rho0);
    // column A: two stacked boxes z in [0, 0.2) and [0.2, 0.4); column B (x > 0.1): a box
    // z in [0, 0.1) under a gap and a box z in [0.3, 0.4) that is not started hydrostatic
    b.add_fluid(Box{{0, 0, 0}, {0.1, 0.2, 0.2}}, {0, 0, 0});
    b.add_fluid(Box{{0, 0, 0.2}, {0.1, 0.2, 0.4}}, {0, 0, 0});
    b.add_fluid(Box{{0.1, 0, 0}, {0.2, 0.2, 0.1}}, {0, 0, 0});
    const std::size_t hydrostatic_end = b.particles().size();
    b.add_fluid(Box{{0.1, 0, 0.3}, {0.2, 0.2, 0.4}}, {0, 0, 0});
    ParticleSet ps = b.take();
    std::vector<char> hydro(ps.size(), 0);
    for (std::size_t i = 0; i < hydrostatic_end; ++i) hydro[i] = 1;
    set_hydrostatic_start(ps, hydro, s);
    double worst = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        double exact;
        if (!hydro[i]) exact = 0.0;  // left at rho0
        else if (ps.x[i] < 0.1) exact = s.rho0 * g * (0.4 - ps.z[i]);
        else exact = s.rho0 * g * ((0.1 - ps.z[i]) + 0.1);  // its own depth plus the 0.1 m box above the gap
        worst = std::max(worst, std::abs(pressure_of(ps, i, s) - exact));
    }
    std::printf("stacked boxes: worst pressure error %.4f Pa (p up to %.0f Pa)\n", worst, s.rho0 * g * 0.4);
    EXPECT_LT(worst, 0.1);
}
