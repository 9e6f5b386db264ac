#pragma once
// Strain rate and shear stress from the SPH velocity gradient.
//   L_ab = sum_j V_j (u_j - u_i)_a (grad_i W_ij)_b   (Monaghan 2005, Rep. Prog. Phys. 68:1703, eq. 2.19)
//   D = (L + L^T)/2, deviatoric part D' = D - tr(D)/3 I (the EoS carries the isotropic part),
//   gd = sqrt(2 D':D')  (= du/dy in simple shear), tau = 2 mu_eff(gd, p) D'.
// See rheology_params.hpp for why this convention gives the rheometer law in simple shear.
#include <cmath>

#include "debrisflow/core/real.hpp"

namespace debrisflow {

/// Symmetric tensor stored as xx, yy, zz, xy, xz, yz.
struct SymTensor {
    Real xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

/// Deviatoric rate of deformation from a velocity gradient L (row-major 3x3, L[a*3+b] = du_a/dx_b).
inline SymTensor deviatoric_strain_rate(const double* L) {
    const double tr = (L[0] + L[4] + L[8]) / 3.0;
    SymTensor d;
    d.xx = static_cast<Real>(L[0] - tr);
    d.yy = static_cast<Real>(L[4] - tr);
    d.zz = static_cast<Real>(L[8] - tr);
    d.xy = static_cast<Real>(0.5 * (L[1] + L[3]));
    d.xz = static_cast<Real>(0.5 * (L[2] + L[6]));
    d.yz = static_cast<Real>(0.5 * (L[5] + L[7]));
    return d;
}

/// gd = sqrt(2 D:D) for a symmetric tensor D.
inline double strain_rate_magnitude(const SymTensor& d) {
    const double dd = double(d.xx) * d.xx + double(d.yy) * d.yy + double(d.zz) * d.zz +
                      2.0 * (double(d.xy) * d.xy + double(d.xz) * d.xz + double(d.yz) * d.yz);
    return std::sqrt(2.0 * dd);
}

}  // namespace debrisflow
