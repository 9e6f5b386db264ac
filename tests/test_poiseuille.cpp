// Plane Poiseuille flow (docs/analytic.md): Newtonian profile within 3% (L2); Bingham via HBP with
// large m: plug half-width and plug speed within 5%.
// Dynamic boundary particles hold the fluid at zero velocity at their own centres, so the
// no-slip wall of the analytic solution is the first boundary layer, at |z| = H + dp/2 (the
// fluid lattice fills |z| < H, the wall lattice starts half a spacing beyond it); mirrored walls
// (docs/model.md §8.1b) put it on the surface, |z| = H.
#include <gtest/gtest.h>

// GCC 12 warns -Wmaybe-uninitialized inside its own AVX-512 intrinsics (GCC bug 105593,
// fixed in GCC 13) when Eigen uses them (x86-64-v4 builds): silenced for these headers only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Dense>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <cmath>

#include "test_support.hpp"

using namespace debrisflow;

namespace {

// The figures under both integrators, and with the shear stress solved implicitly (docs/model.md
// §9.6: the Bingham plug's capped mu_eff, 5x what the step integrates explicitly, solved at the
// step), with the walls at rest and mirrored (§8.1b: the no-slip wall on the boundary surface,
// |z| = H, half a spacing nearer than the first boundary layer).
struct Scheme {
    Integrator integrator;
    ViscousIntegration viscous;
    WallVelocity walls = WallVelocity::AtRest;
    std::string name() const {
        return test::name(integrator) + ", " + viscous_integrations().name_of(viscous) + ", walls " +
               wall_velocities().name_of(walls);
    }
    void apply(CaseDefinition& c) const {
        c.solver.numerics.integrator = integrator;
        c.solver.numerics.viscous_integration = viscous;
        c.solver.numerics.wall_velocity = walls;
    }
    // the analytic no-slip wall: the first boundary layer's centres, or the surface when mirrored
    double wall(double dp) const { return 0.05 + (walls == WallVelocity::Mirrored ? 0.0 : 0.5 * dp); }
};
const Scheme kSchemes[] = {{Integrator::Symplectic, ViscousIntegration::Explicit},
                           {Integrator::Leapfrog, ViscousIntegration::Explicit},
                           {Integrator::Symplectic, ViscousIntegration::Implicit},
                           {Integrator::Symplectic, ViscousIntegration::Implicit, WallVelocity::Mirrored}};

struct Profile {
    std::vector<double> z, u;
};

Profile fluid_profile(const Solver& s) {
    Profile p;
    const auto& ps = s.particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) {
            p.z.push_back(ps.z[i]);
            p.u.push_back(ps.vx[i]);
        }
    return p;
}

}  // namespace

TEST(Poiseuille, NewtonianProfileWithin3PercentL2) {
    for (const Scheme& scheme : kSchemes) {
        SCOPED_TRACE(scheme.name());
        CaseDefinition c = test::load_sample("verification/poiseuille_newtonian.toml");
        scheme.apply(c);
        auto s = test::make_solver(c);
        test::run_until(*s, c.output.end_time);
        const double H = scheme.wall(c.solver.dp), G = c.solver.rho0 * c.solver.gravity[0], mu = c.solver.rheology.mu;
        const Profile p = fluid_profile(*s);
        double num = 0.0, den = 0.0;
        for (std::size_t k = 0; k < p.z.size(); ++k) {
            const double ua = G / (2 * mu) * (H * H - p.z[k] * p.z[k]);
            num += (p.u[k] - ua) * (p.u[k] - ua);
            den += ua * ua;
        }
        const double l2 = std::sqrt(num / den);
        std::printf("Newtonian Poiseuille (%s): L2 error %.2f%% (u_max analytic %.3f m/s)\n", scheme.name().c_str(), 100 * l2,
                    G * H * H / (2 * mu));
        EXPECT_LT(l2, 0.03);
    }
}

TEST(Poiseuille, BinghamPlugWidthAndSpeedWithin5Percent) {
    for (const Scheme& scheme : kSchemes) {
        SCOPED_TRACE(scheme.name());
        CaseDefinition c = test::load_sample("verification/poiseuille_bingham.toml", 0.005);
        scheme.apply(c);
        auto s = test::make_solver(c);
        test::run_until(*s, c.output.end_time);
        const double H = scheme.wall(c.solver.dp), G = c.solver.rho0 * c.solver.gravity[0];
        const double mu = c.solver.rheology.mu, tau_y = c.solver.rheology.tau_y;
        const double y0 = tau_y / G, up = G / (2 * mu) * (H - y0) * (H - y0);
        const Profile p = fluid_profile(*s);
        // The sheared zone is u = u_p - G/(2 mu) (|z| - y0)^2 = A + B|z| + C z^2: a least-squares fit
        // away from the yield surface and the wall gives y0 = -B/(2C) and u_p = A - B^2/(4C).
        std::vector<int> rows;
        for (std::size_t k = 0; k < p.z.size(); ++k)
            if (std::abs(p.z[k]) > 2.5 * y0 && std::abs(p.z[k]) < H - 1.5 * c.solver.dp) rows.push_back(static_cast<int>(k));
        Eigen::MatrixXd A(rows.size(), 3);
        Eigen::VectorXd b(rows.size());
        for (std::size_t r = 0; r < rows.size(); ++r) {
            const double z = std::abs(p.z[rows[r]]);
            A.row(r) << 1.0, z, z * z;
            b(r) = p.u[rows[r]];
        }
        const Eigen::Vector3d coef = A.colPivHouseholderQr().solve(b);
        const double y0_fit = -coef(1) / (2 * coef(2));
        const double up_fit = coef(0) - coef(1) * coef(1) / (4 * coef(2));
        double plug = 0.0;
        int n_plug = 0;
        for (std::size_t k = 0; k < p.z.size(); ++k)
            if (std::abs(p.z[k]) < 0.5 * y0) {
                plug += p.u[k];
                ++n_plug;
            }
        plug /= n_plug;
        std::printf("Bingham Poiseuille (%s): plug half-width %.5f m (analytic %.5f, %+.1f%%), plug speed fit %.4f / "
                    "centreline %.4f m/s (analytic %.4f, %+.1f%% / %+.1f%%)\n", scheme.name().c_str(),
                    y0_fit, y0, 100 * (y0_fit / y0 - 1), up_fit, plug, up, 100 * (up_fit / up - 1), 100 * (plug / up - 1));
        EXPECT_NEAR(y0_fit, y0, 0.05 * y0);
        EXPECT_NEAR(up_fit, up, 0.05 * up);
        EXPECT_NEAR(plug, up, 0.05 * up);
    }
}
