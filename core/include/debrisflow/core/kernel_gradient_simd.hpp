#pragma once
// The kernels' gradient factors F(r) = (dW/dr)/r per SIMD lane, in single precision, for the
// pair loops: the same formulas as wendland_c2::grad_factor() and cubic_spline::grad_factor()
// (kernel_wendland_c2.hpp, kernel_cubic_spline.hpp), which the tests compare them with. Lanes
// at r >= 2h are left to the caller's mask (WendlandC2Gradient does not clamp them to zero).
#include <cmath>

#include "debrisflow/core/simd.hpp"

namespace debrisflow::simd {

struct WendlandC2Gradient {
    Real inv_h, k;  // k = -105/(16 pi h^5)
    explicit WendlandC2Gradient(double h)
        : inv_h(static_cast<Real>(1.0 / h)), k(static_cast<Real>(-105.0 / (16.0 * M_PI * std::pow(h, 5)))) {}
    RealV operator()(const RealV& r) const {
        const RealV a = Real(1) - Real(0.5) * r * inv_h;
        return k * a * a * a;
    }
};

// For q < 1 the factor (-3 q + 9/4 q^2)/(q h) is written as (-3 + 9/4 q)/h, which is also its
// limit at q = 0.
struct CubicSplineGradient {
    Real inv_h, s;  // s = 1/(pi h^5)
    explicit CubicSplineGradient(double h)
        : inv_h(static_cast<Real>(1.0 / h)), s(static_cast<Real>(1.0 / (M_PI * std::pow(h, 5)))) {}
    RealV operator()(const RealV& r) const {
        const RealV q = r * inv_h;
        const RealV a = Real(2) - q;
        RealV g = Real(-0.75) * s * a * a / q;
        stdx::where(q < Real(1), g) = s * (Real(-3) + Real(2.25) * q);
        stdx::where(q >= Real(2), g) = Real(0);
        return g;
    }
};

}  // namespace debrisflow::simd
