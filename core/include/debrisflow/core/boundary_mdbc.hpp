#pragma once
// Modified dynamic boundary condition, mDBC (English, Domínguez, Vacondio, Crespo, Stansby,
// Lind, Chiapponi & Gómez-Gesteira 2021, "Modified dynamic boundary conditions (mDBC) for
// general-purpose smoothed particle hydrodynamics (SPH): application to tank sloshing, dam
// break and fish pass problems", Comp. Part. Mech. 9 (2022) 1-15, §2.3). docs/model.md §8.1a.
//
// Each boundary particle b has a ghost node g = x_b + 2 d n mirrored across the boundary
// surface into the fluid (n the outward normal, d the particle's depth below the surface, which
// lies half a spacing outside the outermost boundary layer). Its density is not integrated: it
// is the fluid's density at g, interpolated with first-order consistency and carried back to b
// along the gradient,
//     [rho_g, grad rho_g] = A^-1 [sum_j m_j W_gj, sum_j m_j grad_g W_gj],
//     A = sum_j V_j [[W_gj, (x_j - x_g)^T W_gj], [grad_g W_gj, grad_g W_gj (x_j - x_g)^T]],
//     rho_b = rho_g + (x_b - x_g) . grad rho_g,
// the sums over the fluid within the support of g (the Taylor expansion rho_j = rho_g +
// (x_j - x_g) . grad rho_g, weighted by W and by grad W). Where A is near singular (|det A| <
// 1e-3, the paper's threshold: a ghost at the fluid's edge) the zeroth-order (Shepard) value
// rho_g = sum m_j W / sum V_j W is used with no gradient; with no fluid at g, rho0. A boundary
// at rest in still water thus carries the hydrostatic pressure of its mirror point instead of
// the compression the fluid has to build against it (DBC), and the fluid's pressure at the wall
// is continuous across it. The wall particles keep DBC's zero velocity (the mirrored no-slip
// velocity is an option of its own under the implicit viscous solve: wall_mirror.cpp, docs/model.md §8.1b).
#include <Eigen/Dense>
#include <cmath>

namespace debrisflow::mdbc {

/// The sums of the interpolation at one ghost node.
struct GhostMoments {
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();

    /// Adds fluid particle j: volume V_j, mass m_j, (rx, ry, rz) = x_g - x_j, w = W(|r|),
    /// f = W'(|r|)/|r| (so grad_g W_gj = f r).
    void add(double volume, double mass, double rx, double ry, double rz, double w, double f) {
        const Eigen::Vector3d r(rx, ry, rz);
        const Eigen::Vector3d gw = f * r;  // grad_g W_gj
        const Eigen::Vector3d xj = -r;     // x_j - x_g
        a(0, 0) += volume * w;
        a.block<1, 3>(0, 1) += volume * w * xj.transpose();
        a.block<3, 1>(1, 0) += volume * gw;
        a.block<3, 3>(1, 1) += volume * gw * xj.transpose();
        b(0) += mass * w;
        b.segment<3>(1) += mass * gw;
    }
};

/// |det A| below this: the zeroth-order value (English et al. 2021).
constexpr double kDeterminantLimit = 1e-3;

/// The boundary particle's density from the moments at its ghost node, (ox, oy, oz) = x_g - x_b.
/// rho0 where no fluid is within the support of the ghost.
inline double boundary_density(const GhostMoments& m, double ox, double oy, double oz, double rho0) {
    if (!(m.a(0, 0) > 0.0)) return rho0;
    const Eigen::PartialPivLU<Eigen::Matrix4d> lu(m.a);  // one factorisation: determinant and solve
    if (std::abs(lu.determinant()) >= kDeterminantLimit) {
        const Eigen::Vector4d s = lu.solve(m.b);
        return s(0) - (ox * s(1) + oy * s(2) + oz * s(3));
    }
    return m.b(0) / m.a(0, 0);
}

}  // namespace debrisflow::mdbc
