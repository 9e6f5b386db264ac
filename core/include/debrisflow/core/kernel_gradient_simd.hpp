#pragma once
// The kernels' gradient factors F(r) = (dW/dr)/r per SIMD lane, in single precision, for the
// pair loops (and W itself, value(), for the artificial stress): the same formulas as
// wendland_c2::grad_factor() / w() and cubic_spline::grad_factor() / w()
// (kernel_wendland_c2.hpp, kernel_cubic_spline.hpp), which the tests compare them with. Lanes
// at r >= 2h are left to the caller's mask (WendlandC2Gradient does not clamp them to zero).
#include <cmath>

#include "debrisflow/core/simd.hpp"

namespace debrisflow::simd {

struct WendlandC2Gradient {
    Real inv_h, k, kw;  // k = -105/(16 pi h^5), kw = 21/(16 pi h^3)
    explicit WendlandC2Gradient(double h)
        : inv_h(static_cast<Real>(1.0 / h)), k(static_cast<Real>(-105.0 / (16.0 * M_PI * std::pow(h, 5)))),
          kw(static_cast<Real>(21.0 / (16.0 * M_PI * h * h * h))) {}
    RealV operator()(const RealV& r) const {
        const RealV a = Real(1) - Real(0.5) * r * inv_h;
        return k * a * a * a;
    }
    /// The kernel itself, W(r) (r < 2h), as wendland_c2::w().
    RealV value(const RealV& r) const {
        const RealV q = r * inv_h;
        const RealV a = Real(1) - Real(0.5) * q;
        const RealV a2 = a * a;
        return kw * a2 * a2 * (Real(2) * q + Real(1));
    }
};

// For q < 1 the factor (-3 q + 9/4 q^2)/(q h) is written as (-3 + 9/4 q)/h, which is also its
// limit at q = 0.
struct CubicSplineGradient {
    Real inv_h, s, sw;  // s = 1/(pi h^5), sw = 1/(pi h^3)
    explicit CubicSplineGradient(double h)
        : inv_h(static_cast<Real>(1.0 / h)), s(static_cast<Real>(1.0 / (M_PI * std::pow(h, 5)))),
          sw(static_cast<Real>(1.0 / (M_PI * h * h * h))) {}
    /// The kernel itself, W(r), as cubic_spline::w().
    RealV value(const RealV& r) const {
        const RealV q = r * inv_h;
        const RealV a = Real(2) - q;
        RealV w = sw * Real(0.25) * a * a * a;
        stdx::where(q < Real(1), w) = sw * (Real(1) - Real(1.5) * q * q + Real(0.75) * q * q * q);
        stdx::where(q >= Real(2), w) = Real(0);
        return w;
    }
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
