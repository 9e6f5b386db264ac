// Mirrored walls (numerics.wall_velocity = "mirrored"; docs/model.md §8.1b): in the viscous
// terms every boundary copy with a ghost node g = x_b + 2 d n (StaticBoundary::compute_ghosts(),
// the nodes of mDBC, English et al. 2021) takes the mirror image of the fluid's velocity there,
//     u_b = 2 u_wall - u_g = -u_g          (Adami, Hu & Adams 2012, J. Comput. Phys. 231:7057, eq. 23),
// so that the velocity vanishes on the boundary surface, half a spacing outside the outer layer,
// and a linear shear profile runs on through the wall particles. u_g is interpolated with
// first-order consistency, as the density is in boundary_mdbc.hpp:
//     [u_g, grad u_g] = A^-1 [sum_j V_j u_j W_gj, sum_j V_j u_j grad_g W_gj],
// so u_g = sum_j w_j u_j with w_j = V_j (c_0 W_gj + F_gj c . (x_g - x_j)), c the first row of
// A^-1 (the Shepard weights V_j W_gj / sum V_k W_gk where |det A| < 1e-3). The weights depend on
// the positions only: built once per evaluation (mirror_weights()), applied to pass 1's
// velocities and to every iterate of the implicit solve (mirror_velocity()), which keeps the
// solve linear.
#include <Eigen/Dense>
#include <cmath>

#include "debrisflow/core/boundary_mdbc.hpp"
#include "debrisflow/core/parallel.hpp"
#include "debrisflow/core/solver.hpp"

namespace debrisflow {

void Solver::mirror_weights() {
    const std::size_t nf = n_fluid_, nw = ps_.size() - nf;
    const Real *x = ps_.x.data(), *y = ps_.y.data(), *z = ps_.z.data();
    MirrorWeights& m = mirror_;
    m.start.assign(nw + 1, 0);
    auto ghost_of = [&](std::size_t k, double& gx, double& gy, double& gz) {
        const std::size_t i = nf + k;
        const std::uint32_t o = origin_[i];
        if (!static_.has_ghost(o)) return false;
        gx = x[i] + static_.ghost_x[o];
        gy = y[i] + static_.ghost_y[o];
        gz = z[i] + static_.ghost_z[o];
        return true;
    };
    // the fluid within the support of each ghost: counts, then the offsets
    parallel_blocks(nw, 256, [&](std::size_t k0, std::size_t k1) {
        NeighbourSearch::RowCache cache;
        for (std::size_t k = k0; k < k1; ++k) {
            double gx, gy, gz;
            if (!ghost_of(k, gx, gy, gz)) continue;
            std::uint32_t count = 0;
            search_.for_each_point_neighbour(gx, gy, gz, x, y, z, [&](std::uint32_t, Real, Real, Real, Real) { ++count; }, &cache);
            m.start[k + 1] = count;
        }
    });
    for (std::size_t k = 0; k < nw; ++k) m.start[k + 1] += m.start[k];
    m.index.resize(m.start[nw]);
    m.weight.resize(m.start[nw]);
    parallel_blocks(nw, 256, [&](std::size_t k0, std::size_t k1) {
        NeighbourSearch::RowCache cache;
        for (std::size_t k = k0; k < k1; ++k) {
            double gx, gy, gz;
            if (m.start[k + 1] == m.start[k] || !ghost_of(k, gx, gy, gz)) continue;
            mdbc::GhostMoments g;
            search_.for_each_point_neighbour(
                gx, gy, gz, x, y, z,
                [&](std::uint32_t j, Real dx, Real dy, Real dz, Real r2) {
                    const double r = std::sqrt(double(r2));
                    g.add(vol_[j], 0.0, dx, dy, dz, kernel_.w(r), kernel_.grad_factor(r));
                },
                &cache);
            // c: the first row of A^-1 (A^T c = e_0), or Shepard's
            Eigen::Vector4d c(1.0 / g.a(0, 0), 0.0, 0.0, 0.0);
            const Eigen::PartialPivLU<Eigen::Matrix4d> lu(g.a.transpose());
            if (std::abs(lu.determinant()) >= mdbc::kDeterminantLimit) c = lu.solve(Eigen::Vector4d::UnitX());
            std::uint32_t e = m.start[k];
            search_.for_each_point_neighbour(
                gx, gy, gz, x, y, z,
                [&](std::uint32_t j, Real dx, Real dy, Real dz, Real r2) {
                    const double r = std::sqrt(double(r2));
                    const double w = kernel_.w(r), f = kernel_.grad_factor(r);
                    m.index[e] = j;
                    m.weight[e] = static_cast<Real>(vol_[j] * (c(0) * w + f * (c(1) * dx + c(2) * dy + c(3) * dz)));
                    ++e;
                },
                &cache);
        }
    });
}

void Solver::mirror_velocity(const Real* const from[3], Real* const to[3]) const {
    const std::size_t nf = n_fluid_, nw = ps_.size() - nf;
    const MirrorWeights& m = mirror_;
    parallel_for(nw, [&](std::size_t k) {
        double u[3] = {0.0, 0.0, 0.0};
        for (std::uint32_t e = m.start[k]; e < m.start[k + 1]; ++e) {
            const std::uint32_t j = m.index[e];
            const double w = m.weight[e];
            for (int a = 0; a < 3; ++a) u[a] += w * from[a][j];
        }
        for (int a = 0; a < 3; ++a) to[a][nf + k] = static_cast<Real>(-u[a]);
    });
}

}  // namespace debrisflow
