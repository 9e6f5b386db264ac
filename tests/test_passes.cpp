// The pass oracle: the solver's fused SIMD pair passes (continuity with density diffusion, the
// velocity gradient, the momentum sums with artificial viscosity, the artificial stress in
// tension and the odd-even correction)
// against a brute-force, double-precision all-pairs evaluation of the same sums as
// docs/model.md states them (§3, §5, §7, §8.4), on a random cloud of fluid with two wall bodies,
// with and without periodicity. scripts/test.sh runs it at the building machine's SIMD width and
// again in an x86-64-v2 build (4 lanes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "debrisflow/core/equation_of_state_tait.hpp"
#include "debrisflow/core/kernel.hpp"
#include "debrisflow/core/particle_builder.hpp"
#include "debrisflow/core/rheology.hpp"
#include "debrisflow/core/simd.hpp"
#include "debrisflow/core/solver.hpp"
#include "debrisflow/core/strain_rate.hpp"

using namespace debrisflow;

namespace {

struct Oracle {
    std::vector<double> drho, ax, ay, az;
    std::vector<std::array<double, 9>> L;
    // per particle: the sum of the magnitudes of the terms, the scale of its rounding error
    std::vector<double> drho_scale, a_scale, L_scale;
};

// Brute force over all pairs, in double precision, from the solver's particle state.
Oracle brute_force(const SolverConfig& cfg, const ParticleSet& ps) {
    const std::size_t n = ps.size();
    const Kernel k{cfg.numerics.kernel, cfg.h()};
    const double h = cfg.h(), support = k.support(), eta2 = 0.01 * h * h;
    const tait::Params eos{cfg.rho0, cfg.sound_speed};
    const auto& num = cfg.numerics;
    const Domain& dom = cfg.domain;
    auto fluid = [&](std::size_t i) { return ps.kind[i] == Kind::Fluid; };
    auto offset = [&](std::size_t i, std::size_t j, double d[3]) {  // x_i - x_j, nearest periodic image
        const double xi[3] = {ps.x[i], ps.y[i], ps.z[i]}, xj[3] = {ps.x[j], ps.y[j], ps.z[j]};
        for (int a = 0; a < 3; ++a) {
            d[a] = xi[a] - xj[a];
            if (dom.periodic[a]) d[a] -= dom.length(a) * std::round(d[a] / dom.length(a));
        }
    };
    auto vol = [&](std::size_t j) { return double(ps.mass[j]) / ps.rho[j]; };
    Oracle o;
    o.drho.assign(n, 0);
    o.drho_scale.assign(n, 0);
    o.L.assign(n, {});
    o.L_scale.assign(n, 0);
    // pass 1: continuity with density diffusion, velocity gradient
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
            if (i == j || (!fluid(i) && !fluid(j))) continue;  // wall-wall pairs add nothing (§8.4)
            double d[3];
            offset(i, j, d);
            const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if (r2 >= support * support) continue;
            const double F = k.grad_factor(std::sqrt(r2));
            const double du[3] = {double(ps.vx[i]) - ps.vx[j], double(ps.vy[i]) - ps.vy[j], double(ps.vz[i]) - ps.vz[j]};
            const double fdot = F * (du[0] * d[0] + du[1] * d[1] + du[2] * d[2]);
            const double cont = double(ps.rho[i]) * vol(j) * fdot;
            double diff = 0;
            const double w = 2.0 * num.delta * h * cfg.sound_speed * F * r2 / (r2 + eta2);
            if (num.diffusion == DensityDiffusion::MolteniColagrossi && fluid(i)) {
                diff = w * (double(ps.rho[i]) - ps.rho[j]) * vol(j);
            } else if (num.diffusion == DensityDiffusion::Fourtakas && fluid(i) && fluid(j)) {
                // rho^H_ji from the exact inverse Tait law (the solver uses its series)
                const double dpH = cfg.rho0 * -(cfg.gravity[0] * d[0] + cfg.gravity[1] * d[1] + cfg.gravity[2] * d[2]);
                const double rhoH = tait::density(dpH, eos) - cfg.rho0;
                diff = w * (double(ps.rho[i]) - ps.rho[j] + rhoH) * vol(j);
            }
            o.drho[i] += cont + diff;
            o.drho_scale[i] += std::abs(cont) + std::abs(diff);
            for (int r = 0; r < 3; ++r)
                for (int q = 0; q < 3; ++q) {
                    const double t = vol(j) * -du[r] * F * d[q];  // V_j (u_j - u_i)_r (grad_i W)_q
                    o.L[i][3 * r + q] += t;
                    o.L_scale[i] += std::abs(t);
                }
        }
    // stresses from the gradients (§5, §6)
    std::vector<std::array<double, 6>> sigma(n);
    std::vector<double> mu_rate(n), p(n);
    for (std::size_t i = 0; i < n; ++i) {
        const SymTensor dd = deviatoric_strain_rate(o.L[i].data());
        const double gd = strain_rate_magnitude(dd);
        p[i] = tait::pressure(ps.rho[i], eos);
        const double mu = mu_eff_capped(gd, p[i], cfg.rheology, num.mu_max);
        mu_rate[i] = std::min(mu, rate_dependent_viscosity(gd, cfg.rheology));
        sigma[i] = {2 * mu * dd.xx - p[i], 2 * mu * dd.yy - p[i], 2 * mu * dd.zz - p[i], 2 * mu * dd.xy, 2 * mu * dd.xz, 2 * mu * dd.yz};
    }
    // pass 2: momentum (§7)
    o.ax.assign(n, 0);
    o.ay.assign(n, 0);
    o.az.assign(n, 0);
    o.a_scale.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        double acc[3] = {0, 0, 0}, scale = 0;
        for (std::size_t j = 0; j < n; ++j) {
            if (i == j || (!fluid(i) && !fluid(j))) continue;
            double d[3];
            offset(i, j, d);
            const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if (r2 >= support * support) continue;
            const double cf = vol(j) * k.grad_factor(std::sqrt(r2));
            const double du[3] = {double(ps.vx[i]) - ps.vx[j], double(ps.vy[i]) - ps.vy[j], double(ps.vz[i]) - ps.vz[j]};
            double s[6];
            for (int c = 0; c < 6; ++c) s[c] = sigma[i][c] + sigma[j][c];
            const double dot = du[0] * d[0] + du[1] * d[1] + du[2] * d[2];
            auto tension = [&](double pk) { return pk < 0 ? -num.artificial_stress * pk : 0.0; };
            if (const double rs = tension(p[i]) + tension(p[j]); rs > 0) {  // Monaghan (2000)
                const double fw = k.w(std::sqrt(r2)) / k.w(cfg.dp);
                for (int c = 0; c < 3; ++c) s[c] -= rs * fw * fw * fw * fw;
            }
            if (num.artificial_viscosity > 0 && dot < 0) {  // Monaghan (1992)
                const double av = num.artificial_viscosity * cfg.sound_speed * h * dot / (r2 + eta2) * 2.0 * ps.rho[i] *
                                  ps.rho[j] / (double(ps.rho[i]) + ps.rho[j]);
                s[0] += av;
                s[1] += av;
                s[2] += av;
            }
            double f[3] = {s[0] * d[0] + s[3] * d[1] + s[4] * d[2], s[3] * d[0] + s[1] * d[1] + s[5] * d[2],
                           s[4] * d[0] + s[5] * d[1] + s[2] * d[2]};
            if (num.viscous_stabilisation) {  // odd-even correction
                const double v = (mu_rate[i] + mu_rate[j]) * r2 / (r2 + eta2);
                for (int a = 0; a < 3; ++a) {
                    double hx = 0;
                    for (int b = 0; b < 3; ++b) hx += 0.5 * (o.L[i][3 * a + b] + o.L[j][3 * a + b]) * d[b];
                    f[a] += v * (du[a] - hx);
                }
            }
            for (int a = 0; a < 3; ++a) {
                acc[a] += cf * f[a];
                scale += std::abs(cf) * (std::abs(s[0]) + std::abs(s[1]) + std::abs(s[2]) + std::abs(s[3]) + std::abs(s[4]) +
                                         std::abs(s[5])) * std::sqrt(r2);
            }
        }
        const double g = fluid(i) ? 1.0 : 0.0;
        o.ax[i] = acc[0] / ps.rho[i] + g * cfg.gravity[0];
        o.ay[i] = acc[1] / ps.rho[i] + g * cfg.gravity[1];
        o.az[i] = acc[2] / ps.rho[i] + g * cfg.gravity[2];
        o.a_scale[i] = scale / ps.rho[i];
    }
    return o;
}

// A random cloud: a jittered fluid block with random velocities and densities in a tank with a
// block inside it (two wall bodies), the walls at densities of their own.
struct Cloud {
    SolverConfig cfg;
    ParticleSet ps;
};

Cloud random_cloud(unsigned seed, bool periodic_x) {
    Cloud c;
    SolverConfig& cfg = c.cfg;
    const double dp = 0.01;
    cfg.dp = dp;
    cfg.rho0 = 2000.0;
    cfg.sound_speed = 15.0;
    cfg.gravity = {1.5, -0.5, -9.81};
    cfg.numerics.artificial_viscosity = 0.05;
    cfg.numerics.artificial_stress = 0.2;  // half the cloud is in tension (rho0 (1 +- 1%))
    cfg.numerics.mu_max = 50.0;
    cfg.rheology.law = rheology_from_name("modified_hbp");
    cfg.rheology.mu = 0.5;
    cfg.rheology.n = 1.05;
    cfg.rheology.m = 20.0;
    cfg.rheology.phi = 0.5;
    cfg.rheology.c = 40.0;
    const double t = 4 * dp;
    cfg.domain.lo = {periodic_x ? 0.0 : -t - dp, -t - dp, -t - dp};
    cfg.domain.hi = {periodic_x ? 0.12 : 0.12 + t + dp, 0.1 + t + dp, 0.2};
    cfg.domain.periodic = {periodic_x, false, false};
    ParticleBuilder b(dp, cfg.rho0);
    b.add_tank(Box{{0, 0, 0}, {0.12, 0.1, 0.2}}, 4, {!periodic_x, !periodic_x, true, true, true, false}, 0);
    b.add_boundary(Box{{0.05, 0.04, 0.0}, {0.07, 0.06, 0.03}}, 1);
    b.add_fluid(Box{{0, 0, 0}, {0.12, 0.1, 0.08}}, {0, 0, 0});
    c.ps = b.take();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ParticleSet& ps = c.ps;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] == Kind::Fluid) {
            ps.x[i] += static_cast<Real>(0.25 * dp * u(rng));
            ps.y[i] += static_cast<Real>(0.25 * dp * u(rng));
            ps.z[i] += static_cast<Real>(0.25 * dp * u(rng));
            ps.vx[i] = static_cast<Real>(0.5 * u(rng));
            ps.vy[i] = static_cast<Real>(0.5 * u(rng));
            ps.vz[i] = static_cast<Real>(0.5 * u(rng));
            ps.rho[i] = static_cast<Real>(cfg.rho0 * (1.0 + 0.01 * u(rng)));
        } else {
            ps.rho[i] = static_cast<Real>(cfg.rho0 * (1.0 + 0.005 * (1.0 + u(rng))));
        }
    }
    return c;
}

// Solver passes against the oracle: |solver - oracle| within `tol` of each particle's scale.
void expect_passes_match(const Cloud& cloud, double tol) {
    Solver s(cloud.cfg, cloud.ps, 2);
    const Rates r = s.evaluate_rates();
    const ParticleSet& ps = s.particles();
    const Oracle o = brute_force(cloud.cfg, ps);
    std::size_t compared = 0, boundary = 0;
    double worst[3] = {0, 0, 0};  // relative to the scale: drho, L, a
    // Each particle's error is measured against the magnitude of its own terms, plus 1e-4 of the
    // largest such magnitude: a pair at the very edge of the support (F ~ 0 there) may fall on
    // either side of it in single and double precision, which matters only where everything else
    // is as small.
    double top[3] = {0, 0, 0};
    for (std::size_t i = 0; i < ps.size(); ++i) {
        top[0] = std::max(top[0], o.drho_scale[i]);
        top[1] = std::max(top[1], o.L_scale[i]);
        top[2] = std::max(top[2], o.a_scale[i]);
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const bool fluid = ps.kind[i] == Kind::Fluid;
        if (!fluid && o.drho_scale[i] == 0.0) continue;  // no fluid partner: nothing to compare
        ASSERT_TRUE(r.active[i]) << "particle " << ps.id[i] << " has fluid partners but was not evaluated";
        ++compared;
        boundary += !fluid;
        if (std::abs(r.drho[i] - o.drho[i]) / o.drho_scale[i] > 1e-3)
            std::printf("  bad %zu id %u kind %d at (%g %g %g) drho %g vs %g scale %g\n", i, ps.id[i], int(ps.kind[i]), ps.x[i], ps.y[i], ps.z[i], r.drho[i], o.drho[i], o.drho_scale[i]);
        worst[0] = std::max(worst[0], std::abs(r.drho[i] - o.drho[i]) / (o.drho_scale[i] + 1e-4 * top[0]));
        for (int a = 0; a < 9; ++a)
            worst[1] = std::max(worst[1], std::abs(r.L[a][i] - o.L[i][a]) / (o.L_scale[i] + 1e-4 * top[1]));
        const double da[3] = {r.ax[i] - o.ax[i], r.ay[i] - o.ay[i], r.az[i] - o.az[i]};
        for (double v : da) worst[2] = std::max(worst[2], std::abs(v) / (o.a_scale[i] + 1e-4 * top[2]));
    }
    std::printf("pass oracle (%d lanes): %zu particles (%zu boundary), worst relative error: drho %.2e, L %.2e, a %.2e\n",
                static_cast<int>(simd::kLanes), compared, boundary, worst[0], worst[1], worst[2]);
    EXPECT_GT(boundary, 100u);
    EXPECT_LT(worst[0], tol);
    EXPECT_LT(worst[1], tol);
    EXPECT_LT(worst[2], tol);
}

}  // namespace

// Tolerance: single-precision sums of about 60 terms each, against double precision, relative
// to the sum of the terms' magnitudes: 1e-5 (float epsilon 6e-8 times the terms; a missing term
// or factor is an error of order 1e-2 or more).
TEST(Passes, MatchBruteForceFourtakasWendlandYieldLaw) {
    expect_passes_match(random_cloud(7, false), 1e-5);
}

TEST(Passes, MatchBruteForceMolteniCubicSplineNewtonianPeriodic) {
    Cloud c = random_cloud(11, true);
    c.cfg.numerics.diffusion = DensityDiffusion::MolteniColagrossi;
    c.cfg.numerics.kernel = KernelType::CubicSpline;
    c.cfg.rheology.law = rheology_from_name("newtonian");
    c.cfg.rheology.mu = 0.2;
    expect_passes_match(c, 1e-5);
}

TEST(Passes, MatchBruteForceWithoutStabilisationOrArtificialViscosityOrStress) {
    Cloud c = random_cloud(13, false);
    c.cfg.numerics.viscous_stabilisation = false;
    c.cfg.numerics.artificial_viscosity = 0.0;
    c.cfg.numerics.artificial_stress = 0.0;
    c.cfg.rheology.law = rheology_from_name("hbp");
    c.cfg.rheology.tau_y = 30.0;
    expect_passes_match(c, 1e-5);
}
