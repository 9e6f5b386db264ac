// The modified dynamic boundary (mDBC; core/boundary_mdbc.hpp, docs/model.md §8.1a; English et
// al. 2021): the first-order interpolation at a ghost node, the ghost nodes of walls and of a
// terrain slope, and a tank at rest whose walls carry the fluid's hydrostatic pressure.
#include <gtest/gtest.h>

#include <cmath>

#include "debrisflow/core/boundary_mdbc.hpp"
#include "debrisflow/core/static_boundary.hpp"
#include "test_support.hpp"

using namespace debrisflow;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

// A linear density field is exact for the first-order interpolation (the Taylor expansion it
// inverts is exact), also at a ghost node on the fluid's edge, where the kernel sum is about
// half and the zeroth-order (Shepard) value is off by the field's change over the support.
TEST(Mdbc, FirstOrderInterpolationCarriesALinearFieldToTheWall) {
    const double dp = 0.1, h = 1.5 * dp, rho0 = 1000.0, ax = 30.0, az = -80.0;  // [kg/m4]
    const Kernel k{KernelType::WendlandC2, h};
    auto field = [&](double x, double z) { return rho0 + ax * x + az * z; };
    // fluid in z > 0, lattice (i + 1/2) dp; the boundary particle at z = -dp/2, its ghost at +dp/2
    const double bx = 0.013, by = -0.021, bz = -0.5 * dp, ox = 0, oy = 0, oz = dp;
    const double gx = bx + ox, gy = by + oy, gz = bz + oz;
    mdbc::GhostMoments m;
    double shepard_num = 0, shepard_den = 0;
    for (int i = -6; i <= 6; ++i)
        for (int j = -6; j <= 6; ++j)
            for (int l = 0; l <= 6; ++l) {
                const double x = (i + 0.5) * dp, y = (j + 0.5) * dp, z = (l + 0.5) * dp;
                const double rx = gx - x, ry = gy - y, rz = gz - z, r = std::sqrt(rx * rx + ry * ry + rz * rz);
                if (r >= 2 * h) continue;
                const double rho = field(x, z), vol = dp * dp * dp, mass = rho * vol;
                m.add(vol, mass, rx, ry, rz, k.w(r), k.grad_factor(r));
                shepard_num += mass * k.w(r);
                shepard_den += vol * k.w(r);
            }
    const double exact = field(bx, bz);
    const double got = mdbc::boundary_density(m, ox, oy, oz, rho0);
    std::printf("mDBC: linear field at the wall %.6f against %.6f; Shepard at the ghost %.3f against %.3f\n", got, exact,
                shepard_num / shepard_den, field(gx, gz));
    EXPECT_NEAR(got, exact, 1e-9 * exact);
    // the test can fail: the zeroth-order value misses the gradient by more than 0.5 kg/m3
    EXPECT_GT(std::abs(shepard_num / shepard_den - field(gx, gz)), 0.5);
    // no fluid at the ghost: rho0
    EXPECT_NEAR(mdbc::boundary_density(mdbc::GhostMoments{}, ox, oy, oz, rho0), rho0, 1e-12 * rho0);
}

namespace {
// Boundary particles of a lattice, at rho0.
ParticleSet lattice(const std::function<bool(int, int, int)>& keep, const std::function<std::array<double, 3>(int, int, int)>& at,
                    int n, double dp) {
    ParticleSet ps;
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
            for (int l = -n; l <= n; ++l)
                if (keep(i, j, l)) {
                    const auto p = at(i, j, l);
                    ps.add(static_cast<Real>(p[0]), static_cast<Real>(p[1]), static_cast<Real>(p[2]),
                           static_cast<Real>(1000.0 * dp * dp * dp), 1000.0f, Kind::Boundary, 0);
                }
    return ps;
}
}  // namespace

// A flat floor 4 layers deep (its face at z = 0, layers at -dp/2, -3dp/2, ...): the ghost of
// layer k (from the top) lies at 2 (k + 1/2) dp straight up, the mirror of the particle in the
// face (the floor's underside, nearer to its lowest layers, faces down and gives way). On a 25 degree terrain slope of vertical columns (the terrain lattice, docs/model.md
// §10.2: the top particle on the surface, the others dp apart below it) the normal is the
// slope's and the depth is measured normal to the slope: dp/2 + k dp cos(theta).
TEST(Mdbc, GhostNodesMirrorEachParticleAcrossTheSurface) {
    const double dp = 0.1, h = 1.73 * dp;
    const Kernel k{KernelType::WendlandC2, h};
    Domain dom;
    dom.lo = {-3, -3, -3};
    dom.hi = {3, 3, 3};
    {
        const ParticleSet floor = lattice([](int, int, int l) { return l < 0 && l >= -4; },
                                          [&](int i, int j, int l) { return std::array<double, 3>{i * dp, j * dp, (l + 0.5) * dp}; },
                                          12, dp);
        StaticBoundary sb(dom, 2.5 * h, floor);
        sb.compute_ghosts(k, dp, 1000.0, {0, 0, 1});
        double worst = 0;
        int checked = 0;
        for (std::size_t q = 0; q < sb.size(); ++q) {
            if (std::abs(sb.x[q]) > 0.6 || std::abs(sb.y[q]) > 0.6) continue;  // away from the edges
            const int layer = static_cast<int>(std::lround(-sb.z[q] / dp - 0.5));  // 0 at the top
            ASSERT_TRUE(sb.has_ghost(q)) << "layer " << layer;
            worst = std::max({worst, std::abs(sb.ghost_x[q]) / dp, std::abs(sb.ghost_y[q]) / dp,
                              std::abs(sb.ghost_z[q] - 2 * (layer + 0.5) * dp) / dp});
            ++checked;
        }
        std::printf("mDBC floor: %d ghosts, worst offset error %.2e dp\n", checked, worst);
        EXPECT_GT(checked, 300);
        EXPECT_LT(worst, 1e-4);
    }
    {
        const double th = 25.0 * kDeg, t = std::tan(th);
        // column (i, j) under the surface z = -x tan(theta), 5 particles deep
        const ParticleSet slope = lattice([](int, int, int l) { return l <= 0 && l >= -4; },
                                          [&](int i, int j, int l) { return std::array<double, 3>{i * dp, j * dp, -i * dp * t + l * dp}; },
                                          10, dp);
        StaticBoundary sb(dom, 2.5 * h, slope);
        sb.compute_ghosts(k, dp, 1000.0, {0, 0, 1});
        const double nx = std::sin(th), nz = std::cos(th);
        double worst_angle = 0, worst_depth = 0;
        int checked = 0;
        for (std::size_t q = 0; q < sb.size(); ++q) {
            if (std::abs(sb.x[q]) > 0.5 || std::abs(sb.y[q]) > 0.5) continue;
            const double below = -(sb.z[q] + sb.x[q] * t) / dp;  // particles below the surface in its column
            const int layer = static_cast<int>(std::lround(below));
            if (layer > 2) continue;  // the deepest layers are out of the fluid's reach
            ASSERT_TRUE(sb.has_ghost(q)) << "layer " << layer;
            const double len = std::sqrt(sb.ghost_x[q] * sb.ghost_x[q] + sb.ghost_y[q] * sb.ghost_y[q] + sb.ghost_z[q] * sb.ghost_z[q]);
            const double cosang = (sb.ghost_x[q] * nx + sb.ghost_z[q] * nz) / len;
            worst_angle = std::max(worst_angle, std::acos(std::min(1.0, cosang)) / kDeg);
            worst_depth = std::max(worst_depth, std::abs(0.5 * len - (0.5 * dp + layer * dp * std::cos(th))) / dp);
            ++checked;
        }
        std::printf("mDBC 25 deg slope: %d ghosts, worst normal %.2f deg off, worst depth error %.3f dp\n", checked,
                    worst_angle, worst_depth);
        EXPECT_GT(checked, 100);
        EXPECT_LT(worst_angle, 2.0);
        EXPECT_LT(worst_depth, 0.05);
    }
}

// The tank of test_hydrostatic.cpp at rest under mDBC: the fluid's pressure within 3% of rho0 g
// depth away from the walls, and the first layer of the floor at the fluid's hydrostatic
// pressure extrapolated to it, rho0 g (surface - z_b), within 3%, the fluid at rest. (DBC, with
// the hydrostatic start of its walls, holds the same tank at 101.6% with a largest speed of
// 0.0018 m/s, against mDBC's 102.3% and 0.011 m/s; 2026-12-18.)
TEST(Mdbc, TankAtRestTheFloorCarriesTheFluidsHydrostaticPressure) {
    for (const Integrator integrator : test::kIntegrators) {
        SCOPED_TRACE(test::name(integrator));
        const double dp = 0.02;
        CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", dp);
        c.solver.numerics.integrator = integrator;
        c.solver.numerics.boundary = BoundaryModel::Mdbc;
        auto s = test::make_solver(c);
        test::run_until(*s, 0.8, [](const Solver&) {});
        const auto& ps = s->particles();
        const double g = 9.81, rho0 = c.solver.rho0, h = c.solver.h();
        const test::TankState tank = test::tank_state(ps, dp);
        const double surface = tank.surface, umax = tank.max_speed;
        double worst_fluid = 0, floor_sum = 0, floor_ref = 0, worst_floor = 0;
        int fluid_checked = 0, floor_checked = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            const double depth = surface - ps.z[i];
            const bool mid = ps.x[i] > 2 * h && ps.x[i] < 0.3 - 2 * h;
            if (ps.kind[i] == Kind::Fluid && mid && ps.z[i] > 2 * h && depth > 2 * h) {
                worst_fluid = std::max(worst_fluid, std::abs(ps.p[i] - rho0 * g * depth) / (rho0 * g * depth));
                ++fluid_checked;
            } else if (ps.kind[i] == Kind::Boundary && mid && std::abs(ps.z[i] + 0.5 * dp) < 0.1 * dp) {
                const double ref = rho0 * g * depth;
                worst_floor = std::max(worst_floor, std::abs(ps.p[i] - ref) / ref);
                floor_sum += ps.p[i];
                floor_ref += ref;
                ++floor_checked;
            }
        }
        std::printf("mDBC tank (%s): fluid worst pressure error %.2f%% (%d), floor's first layer %.2f%% of rho0 g (H - z) "
                    "on average, worst %.2f%% (%d), max speed %.4f m/s\n",
                    test::name(integrator).c_str(), 100 * worst_fluid, fluid_checked, 100 * floor_sum / floor_ref,
                    100 * worst_floor, floor_checked, umax);
        ASSERT_GT(fluid_checked, 20);
        ASSERT_GT(floor_checked, 5);
        EXPECT_LT(worst_fluid, 0.03);
        EXPECT_LT(worst_floor, 0.03);
        EXPECT_LT(umax, 0.01 * std::sqrt(g * 0.3));
    }
}

// Mirrored walls (numerics.wall_velocity = "mirrored", docs/model.md §8.1b): a linear shear
// u_x = G z over the periodic box's floor (its surface at z = 0, half a spacing above the top
// wall layer), 8 layers deep. Every wall particle takes the mirror image of the fluid's velocity
// at its ghost, -u(-z_b) = G z_b: the profile runs on through the wall, so the fluid's velocity
// gradient at the first layers is what it is in the interior (layer 4, out of reach of both the
// floor and the free surface), 0.5% of G. With the walls at rest the first layer's gradient is
// 0.71 G (2026-12-24).
TEST(Mdbc, MirroredWallsCarryALinearShearThroughTheFloor) {
    const double G = 0.5;  // [1/s]
    std::string text = test::read_file(test::sample("verification/bed_rheology_slope.toml"));
    const std::string shallow = "max = [1.5, 1.0, 0.3]";
    ASSERT_NE(text.find(shallow), std::string::npos);
    text.replace(text.find(shallow), shallow.size(), "max = [1.5, 1.0, 0.8]");
    const std::string bed = "[basal_friction]\nlaw = \"rheology\"\nbodies = [\"bed\"]\n";
    ASSERT_NE(text.find(bed), std::string::npos);
    text.erase(text.find(bed), bed.size());  // the rheology meets the floor
    double first[2] = {}, interior[2] = {};
    for (const bool mirrored : {false, true}) {
        const CaseDefinition c = parse_case(text, test::sample("verification/bed_rheology_slope.toml"),
                                            {"numerics.viscous_integration=\"implicit\"",
                                             std::string("numerics.wall_velocity=") + (mirrored ? "\"mirrored\"" : "\"at_rest\"")});
        ParticleSet ps = build_particles(c);
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] == Kind::Fluid) ps.vx[i] = static_cast<Real>(G * ps.z[i]);
        Solver s(c.solver, std::move(ps), static_cast<int>(c.body_names().size()));
        const Rates r = s.evaluate_rates();
        const ParticleSet& p = s.particles();
        double sum[8] = {}, n[8] = {};
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.kind[i] != Kind::Fluid) continue;
            const int k = static_cast<int>(std::floor(p.z[i] / 0.1));
            if (k < 0 || k > 7) continue;
            sum[k] += r.L[2][i];  // du_x/dz
            n[k] += 1;
        }
        first[mirrored] = sum[0] / n[0] / G;
        interior[mirrored] = sum[4] / n[4] / G;
        std::printf("walls %s: du_x/dz / G from the floor up:", mirrored ? "mirrored" : "at rest");
        for (int k = 0; k < 8; ++k) std::printf(" %.5f", sum[k] / n[k] / G);
        std::printf("\n");
    }
    // within 0.5% of G, as in the interior (the lattice's consistency and the hydrostatic start's
    // volumes, 1 - 0.3% from the top of the checked layers to the floor)
    EXPECT_NEAR(first[1], 1.0, 0.005);
    EXPECT_NEAR(interior[1], 1.0, 0.005);
    // the test can fail: at rest the first layer misses the part of its support below the floor
    EXPECT_LT(first[0], 0.9);
}
