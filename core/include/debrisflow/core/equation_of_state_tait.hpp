#pragma once
// Tait equation of state for weakly compressible SPH: Batchelor (1967), Monaghan (1994)
// J. Comput. Phys. 110:399, eq. (3.5); docs/model.md §4, eqs. (9)-(11):
//   p = B ((rho/rho0)^gamma - 1),  B = Cs^2 rho0 / gamma,  gamma = 7,
//   Cs = beta sqrt(g h_max) with beta = 10 (h_max: largest initial flow height).
#include <cmath>

namespace debrisflow::tait {

constexpr double gamma = 7.0;

struct Params {
    double rho0 = 1000.0;  // reference density [kg/m3]
    double cs = 10.0;      // speed of sound [m/s]
    double b() const { return cs * cs * rho0 / gamma; }
};

inline double sound_speed_from_height(double g, double h_max, double beta = 10.0) {
    return beta * std::sqrt(g * h_max);
}

inline double pressure(double rho, const Params& prm) {
    const double r = rho / prm.rho0;
    const double r2 = r * r;
    const double r4 = r2 * r2;
    return prm.b() * (r4 * r2 * r - 1.0);
}

/// The local speed of sound c = sqrt(dp/drho) = Cs (rho/rho0)^((gamma - 1)/2) (docs/model.md
/// (11a)): 3.4 Cs at rho = 1.5 rho0.
inline double local_sound_speed(double rho, const Params& prm) {
    const double r = rho / prm.rho0;
    return prm.cs * r * r * r;  // (gamma - 1)/2 = 3
}

/// Inverse of pressure(): the density at which the EoS gives p.
inline double density(double p, const Params& prm) {
    return prm.rho0 * std::pow(1.0 + p / prm.b(), 1.0 / gamma);
}

}  // namespace debrisflow::tait
