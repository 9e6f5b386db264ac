#pragma once
// Cubic B-spline kernel in 3D: Monaghan & Lattanzio (1985), A&A 149:135, eq. (21);
//   W(q) = 1/(pi h^3) * { 1 - 3/2 q^2 + 3/4 q^3   (0 <= q < 1)
//                         1/4 (2 - q)^3          (1 <= q < 2) },  q = r/h.
// Gradient factor F(r) = (dW/dr)/r.
#include <cmath>

namespace debrisflow::cubic_spline {

constexpr double support_factor = 2.0;

inline double w(double r, double h) {
    const double q = r / h;
    const double s = 1.0 / (M_PI * h * h * h);
    if (q < 1.0) return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) {
        const double a = 2.0 - q;
        return s * 0.25 * a * a * a;
    }
    return 0.0;
}

inline double grad_factor(double r, double h) {
    const double q = r / h;
    const double s = 1.0 / (M_PI * h * h * h * h);  // d/dr = (1/h) d/dq
    if (q < 1e-12) return s * (-3.0) / h;            // limit of (-3q + 9/4 q^2)/(q h)
    if (q < 1.0) return s * (-3.0 * q + 2.25 * q * q) / (q * h);
    if (q < 2.0) {
        const double a = 2.0 - q;
        return s * (-0.75 * a * a) / (q * h);
    }
    return 0.0;
}

}  // namespace debrisflow::cubic_spline
