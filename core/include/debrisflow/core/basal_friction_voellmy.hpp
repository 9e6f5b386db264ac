#pragma once
// Voellmy-type basal friction (Voellmy 1955, Schweiz. Bauzeitung 73; the form of the 2D
// debris-flow and avalanche tools: Christen, Kowalski & Bartelt 2010, Cold Reg. Sci. Technol.
// 63:1-14, eq. 5 (RAMMS); AvaFrame com1DFA "Voellmy"): the shear stress of the bed on the flow,
// opposing its sliding velocity u along the bed,
//   tau_b = mu sigma_n + rho g |u|^2 / xi,
// sigma_n = max(0, normal stress on the bed), mu the Coulomb friction coefficient [-], xi the
// turbulent coefficient [m/s2]. docs/model.md "Voellmy basal friction" says how the solver
// applies it (the bed made free-slip for the bulk rheology, this traction instead).
#include <algorithm>
#include <cmath>

namespace debrisflow::voellmy {

struct Params {
    double mu = 0.2;     // Coulomb friction coefficient [-]
    double xi = 200.0;   // turbulent coefficient [m/s2]
};

/// tau_b [Pa] for the normal stress sigma_n [Pa], the sliding speed [m/s], density [kg/m3] and
/// gravity g [m/s2].
inline double bed_shear_stress(const Params& p, double sigma_n, double speed, double rho, double g) {
    return p.mu * std::max(0.0, sigma_n) + rho * g * speed * speed / p.xi;
}

/// Terminal speed of a layer of depth h [m] (normal to the bed) on a uniform slope theta [rad]
/// under this friction alone: g sin(theta) = mu g cos(theta) + g u^2 / (xi h), so
/// u = sqrt(xi h (sin(theta) - mu cos(theta))); 0 where the slope does not overcome mu.
inline double terminal_speed(const Params& p, double h, double theta) {
    const double drive = std::sin(theta) - p.mu * std::cos(theta);
    return drive > 0 ? std::sqrt(p.xi * h * drive) : 0.0;
}

}  // namespace debrisflow::voellmy
