#pragma once
// Wendland C2 kernel in 3D.
// H. Wendland (1995), Adv. Comput. Math. 4:389-396, eq. for psi_{3,1};
// SPH normalisation as in Dehnen & Aly (2012), MNRAS 425:1068, Table 1:
//   W(q) = 21/(16 pi h^3) (1 - q/2)^4 (2q + 1),  q = r/h,  support 2h.
// dW/dr = 21/(16 pi h^3) * (-5 q/h) (1 - q/2)^3, so the gradient factor
//   F(r) = (dW/dr)/r = -105/(16 pi h^5) (1 - q/2)^3  needs no division by r.
#include <cmath>

namespace debrisflow::wendland_c2 {

constexpr double support_factor = 2.0;  // support radius / h

inline double w(double r, double h) {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double a = 1.0 - 0.5 * q;
    return 21.0 / (16.0 * M_PI * h * h * h) * a * a * a * a * (2.0 * q + 1.0);
}

inline double grad_factor(double r, double h) {
    const double q = r / h;
    if (q >= 2.0) return 0.0;
    const double a = 1.0 - 0.5 * q;
    return -105.0 / (16.0 * M_PI * h * h * h * h * h) * a * a * a;
}

}  // namespace debrisflow::wendland_c2
