// Kernel normalisation (integral of W = 1) and gradient properties, against exact values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "debrisflow/core/kernel.hpp"
#include "debrisflow/core/kernel_gradient_simd.hpp"

using namespace debrisflow;

namespace {

// Midpoint-rule integral of W over a fine lattice covering the support.
double lattice_integral(const Kernel& k, double spacing) {
    const double s = k.support();
    const int n = static_cast<int>(std::ceil(s / spacing));
    double sum = 0.0;
    for (int i = -n; i < n; ++i)
        for (int j = -n; j < n; ++j)
            for (int l = -n; l < n; ++l) {
                const double x = (i + 0.5) * spacing, y = (j + 0.5) * spacing, z = (l + 0.5) * spacing;
                sum += k.w(std::sqrt(x * x + y * y + z * z));
            }
    return sum * spacing * spacing * spacing;
}

}  // namespace

TEST(Kernel, WendlandAndCubicIntegrateToOne) {
    for (KernelType t : {KernelType::WendlandC2, KernelType::CubicSpline}) {
        Kernel k{t, 0.01};
        EXPECT_NEAR(lattice_integral(k, k.h / 12.0), 1.0, 1e-3) << kernel_name(t);
    }
}

TEST(Kernel, VanishesAtSupportAndIsPositiveInside) {
    for (KernelType t : {KernelType::WendlandC2, KernelType::CubicSpline}) {
        Kernel k{t, 0.02};
        EXPECT_NEAR(k.w(k.support()), 0.0, 1e-12);
        EXPECT_EQ(k.w(1.01 * k.support()), 0.0);
        EXPECT_GT(k.w(0.99 * k.support()), 0.0);
        EXPECT_EQ(k.grad_factor(1.01 * k.support()), 0.0);
    }
}

TEST(Kernel, GradientMatchesFiniteDifference) {
    for (KernelType t : {KernelType::WendlandC2, KernelType::CubicSpline}) {
        Kernel k{t, 0.05};
        for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
            const double r = q * k.h, e = 1e-7;
            const double dwdr = (k.w(r + e) - k.w(r - e)) / (2 * e);
            EXPECT_NEAR(k.grad_factor(r) * r, dwdr, 1e-6 * std::abs(dwdr) + 1e-9) << kernel_name(t) << " q=" << q;
            EXPECT_LT(k.grad_factor(r), 0.0);
        }
    }
}

// The per-lane gradient factors of the pair loops against the kernels' own (double) ones, over
// the whole support including r = 0 and both branches of the cubic spline. Single precision:
// within 1e-6 of the kernel's largest |F| (at r = 0); near r = 2h, where F -> 0, 2 - q cancels
// and only that absolute bound is meaningful.
TEST(Kernel, SimdGradientFactorsAndValuesMatchTheKernels) {
    const double h = 0.05;
    const simd::WendlandC2Gradient wendland(h);
    const simd::CubicSplineGradient cubic(h);
    const double scale_w = std::abs(Kernel{KernelType::WendlandC2, h}.grad_factor(0.0));
    const double scale_c = std::abs(Kernel{KernelType::CubicSpline, h}.grad_factor(0.0));
    for (double q0 = 0.0; q0 < 2.0; q0 += 0.1) {
        // lanes q0, q0 + 0.01, ... (all below 2)
        const simd::RealV r([&](auto l) { return static_cast<Real>(std::min(q0 + 0.01 * double(l), 1.999) * h); });
        const simd::RealV gw = wendland(r), gc = cubic(r), vw = wendland.value(r), vc = cubic.value(r);
        for (std::size_t l = 0; l < simd::RealV::size(); ++l) {
            const double rl = double(r[l]);
            const double ew = Kernel{KernelType::WendlandC2, h}.grad_factor(rl);
            const double ec = Kernel{KernelType::CubicSpline, h}.grad_factor(rl);
            EXPECT_NEAR(double(gw[l]), ew, 1e-6 * scale_w) << "Wendland r=" << rl;
            EXPECT_NEAR(double(gc[l]), ec, 1e-6 * scale_c) << "cubic r=" << rl;
            // the kernel values (the artificial stress's f = W(r)/W(dp)), within 1e-6 of W(0)
            const Kernel kw{KernelType::WendlandC2, h}, kc{KernelType::CubicSpline, h};
            EXPECT_NEAR(double(vw[l]), kw.w(rl), 1e-6 * kw.w(0.0)) << "Wendland W r=" << rl;
            EXPECT_NEAR(double(vc[l]), kc.w(rl), 1e-6 * kc.w(0.0)) << "cubic W r=" << rl;
        }
    }
}

TEST(Kernel, LatticeGradientSumsGiveZeroAndIdentity) {
    // On a full lattice of spacing dp around particle i (h = 1.5 dp):
    //   sum_j V_j grad_i W_ij = 0           (the gradient of a constant; needs antisymmetric pairs)
    //   sum_j V_j (x_j - x_i) (x) grad_i W_ij = I   (the identity the velocity-gradient estimate uses)
    // to 2% (the lattice sum of a kernel of support 3 dp, not the exact integral).
    for (KernelType t : {KernelType::WendlandC2, KernelType::CubicSpline}) {
        const double dp = 0.01;
        Kernel k{t, 1.5 * dp};
        double g[3] = {0, 0, 0}, m[3][3] = {{0}};
        const int n = 4;
        for (int a = -n; a <= n; ++a)
            for (int b = -n; b <= n; ++b)
                for (int c = -n; c <= n; ++c) {
                    // x_i - x_j: i sits off the lattice, so every lattice point is a neighbour and the
                    // lattice is not symmetric about it
                    const double d[3] = {0.0013 - a * dp, -0.0021 - b * dp, 0.0007 - c * dp};
                    const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                    const double f = k.grad_factor(r) * dp * dp * dp;
                    for (int u = 0; u < 3; ++u) {
                        g[u] += f * d[u];
                        for (int v = 0; v < 3; ++v) m[u][v] += -d[u] * f * d[v];
                    }
                }
        for (int u = 0; u < 3; ++u) {
            EXPECT_NEAR(g[u] * k.h, 0.0, 0.02) << kernel_name(t);
            for (int v = 0; v < 3; ++v) EXPECT_NEAR(m[u][v], u == v ? 1.0 : 0.0, 0.02) << kernel_name(t);
        }
    }
}

TEST(Kernel, NamesRoundTripAndUnknownIsRejected) {
    EXPECT_EQ(kernel_from_name("wendland"), KernelType::WendlandC2);
    EXPECT_EQ(kernel_from_name("cubic_spline"), KernelType::CubicSpline);
    EXPECT_THROW(kernel_from_name("gaussian"), std::invalid_argument);
}

#include "debrisflow/core/density_diffusion.hpp"
#include "debrisflow/core/equation_of_state_tait.hpp"

TEST(DensityDiffusion, HydrostaticDensityDifferenceMatchesTheInvertedTaitLaw) {
    // rho^H_ji = rho0 ((1 + dp/B)^(1/7) - 1) exactly, against the series the solver uses
    const tait::Params eos{1000.0, 20.0};
    for (double dz : {-0.03, -0.005, 0.005, 0.03}) {
        const double dp = 1000.0 * -9.81 * dz;  // rho0 g.(x_j - x_i) with g = (0, 0, -9.81)
        const double exact = tait::density(dp, eos) - 1000.0;
        const double s = dp / eos.b();
        EXPECT_NEAR(density_diffusion::hydrostatic_density_difference(1000.0, s), exact, 1000.0 * std::abs(s * s * s))
            << "dz = " << dz;
    }
}

TEST(Tait, LocalSoundSpeedIsTheSlopeOfThePressureLaw) {
    // c^2 = dp/drho of (9), by a central difference: Cs at rho0, Cs (rho/rho0)^3 elsewhere
    const tait::Params eos{2000.0, 60.0};
    for (double r : {0.98, 1.0, 1.03, 1.5}) {
        const double rho = r * eos.rho0, d = 1e-4 * eos.rho0;
        const double slope = (tait::pressure(rho + d, eos) - tait::pressure(rho - d, eos)) / (2 * d);
        EXPECT_NEAR(tait::local_sound_speed(rho, eos), std::sqrt(slope), 1e-6 * std::sqrt(slope)) << "rho/rho0 = " << r;
    }
    EXPECT_NEAR(tait::local_sound_speed(2000.0, eos), 60.0, 1e-12);
}
