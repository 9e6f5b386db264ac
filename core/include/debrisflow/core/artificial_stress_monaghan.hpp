#pragma once
// Artificial stress against the tensile instability: Monaghan (2000), J. Comput. Phys. 159:290,
// "SPH without a tensile instability", eqs. (3.2)-(3.5) and §4 (for a fluid in tension,
// epsilon = 0.2 with n = 4); Gray, Monaghan & Swift (2001), Comput. Methods Appl. Mech. Engrg.
// 190:6641. Bui et al. (2008), the column collapse's reference, use it for soil. docs/model.md §7.5.
//
// Where the pressure is negative, particles attract each other and SPH lets them clump: they
// fall onto one point, where grad W = 0 holds them, and no pressure can part them again. The
// artificial stress adds, per pair, a repulsion that grows as the two close below the initial
// spacing dp:
//   R_i = epsilon max(0, -p_i)              (none without tension; walls are never in tension, §8.2)
//   sigma_i + sigma_j  +=  -(R_i + R_j) f^n,   f = W(r_ij) / W(dp),   n = 4,
// i.e. an extra pressure (R_i + R_j) f^4 between the two (Monaghan's m_j (R_i/rho_i^2 + R_j/rho_j^2)
// f^n grad W in the stress form of our momentum sum, §7.1). At r = dp, f = 1; the pair's
// pressure term itself is -(p_i + p_j), so with epsilon = 0.2 it cancels a fifth of the pull
// at the lattice spacing and overwhelms it closer in. T is Real or simd::RealV.
#include "debrisflow/core/simd.hpp"

namespace debrisflow::artificial_stress {

/// R_i of one particle from its pressure.
template <class T>
DEBRISFLOW_INLINE inline T own_stress(const T& p, Real epsilon) {
    return epsilon * simd::where_negative(p, -p);
}

/// The isotropic stress added to sigma_i + sigma_j: -(R_i + R_j) f^4, f = W(r) / W(dp).
template <class T>
DEBRISFLOW_INLINE inline T pair_stress(const T& r_sum, const T& w, Real inv_w_dp) {
    const T f = w * inv_w_dp;
    const T f2 = f * f;
    return -(r_sum * f2 * f2);
}

}  // namespace debrisflow::artificial_stress
