// The shear stress integrated implicitly (numerics.viscous_integration = "implicit";
// docs/model.md §9.6). At each stage of the step (the predictor's half step, the corrector's
// full step; the leapfrog's one kick) the fluid's velocities b, kicked by every force but the
// shear stress, are replaced by the solution v of
//
//     v - s a_tau(v) = b,    a_tau(v)_i = (1/rho_i) sum_j V_j (tau_i + tau_j) . grad_i W_ij,
//     tau_i = 2 mu_i D'_i(v),  L_i(v) = sum_j V_j (v_j - v_i) (x) grad_i W_ij        (docs/model.md (12), (25))
//
// (s the stage's span, mu_i the apparent viscosity mu_eff of the stage's evaluation, frozen;
// boundary copies at rest, v = 0: a Dirichlet condition; an inlet's held particles keep theirs):
// backward Euler for the shear stress, the scheme of Takahashi et al. (2015) and Weiler et al.
// (2018) with the two-step form (25) of the explicit code, and the u_ij part of the odd-even
// term (27) with the law's tangent viscosity. With the pair sums of the explicit
// passes, a_tau = -G^T diag(V 2 mu) P G in the inner products weighted by the masses (velocities)
// and the volumes (tensors), G the gradient above and P the symmetric deviatoric projection, so
// the matrix M (I - s a_tau) is symmetric positive definite: preconditioned conjugate gradients in
// the mass-weighted inner product, Jacobi-preconditioned by an estimate of the diagonal
// (viscous_diagonal()). Under mirrored walls (wall_mirror.cpp, docs/model.md §8.1b) the copies
// take the mirror image of the iterate's fluid rows at their ghosts instead of 0: the operator
// stays linear but is no longer symmetric, and BiCGSTAB replaces the conjugate gradients
// (viscous_bicgstab()). The yield term's stiffness (mu_eff = tau_y m at rest, far above what the
// explicit step allows, docs/model.md §6.7) then damps the velocity differences of a plug instead
// of amplifying them.
#include <algorithm>
#include <cmath>

#include "debrisflow/core/kernel_gradient_simd.hpp"
#include "debrisflow/core/strain_rate.hpp"
#include "solver_pair_loops.hpp"

namespace debrisflow {

using pair_loops::BlockPairs;
using pair_loops::screen_block;
using simd::RealV;
namespace stdx = simd::stdx;

template <class F>
void Solver::with_gradient(const F& f) const {
    if (kernel_.type == KernelType::WendlandC2) f(simd::WendlandC2Gradient(kernel_.h));
    else f(simd::CubicSplineGradient(kernel_.h));
}

// vw_.L = L(in) for every active particle (the boundary copies' rows from their fluid partners,
// in = 0 at the copies), as pass 1 sums it; not across a free-slip bed.
template <class Grad>
void Solver::viscous_gradient(const Grad& grad, const Real* const in[3]) {
    const double h = kernel_.h;
    struct PairContext {
        Fields fd;
        const Real* in[3];
        Real* L[9];
        Grad grad;
        Real s2;
        const Real* slip;
    } shared{fields(), {in[0], in[1], in[2]}, {}, grad, static_cast<Real>(4.0 * h * h),
             cfg_.basal.enabled() ? slip_.data() : nullptr};
    for (int a = 0; a < 9; ++a) shared.L[a] = vw_.L[a].data();
    parallel_for(ps_.size(), [&](std::size_t i) {
        for (int a = 0; a < 9; ++a) shared.L[a][i] = 0;
    });
    for_each_group_parallel([&](std::size_t i, PairCaches& cache) DEBRISFLOW_INLINE {
        const PairContext c = shared;
        const Fields& fd = c.fd;
        const Real ui[3] = {c.in[0][i], c.in[1][i], c.in[2][i]}, voli = fd.volume[i];
        RealV li[9];
        for (auto& v : li) v = 0;
        for_each_pair_range(i, cache, [&](std::uint32_t begin, std::uint32_t end, Real qx, Real qy, Real qz) DEBRISFLOW_INLINE {
            simd::for_each_block(begin, end, [&](const auto& b) DEBRISFLOW_INLINE {
                const BlockPairs p = screen_block(b, qx, qy, qz, c.s2, fd.x, fd.y, fd.z, fd.fluid);
                if (stdx::none_of(p.m)) return;
                const RealV f = simd::select(p.m, c.grad(simd::sqrt(p.r2)));
                const RealV volj = b.load(fd.volume);
                const RealV du[3] = {ui[0] - b.load(c.in[0]), ui[1] - b.load(c.in[1]), ui[2] - b.load(c.in[2])};
                pair_loops::add_velocity_gradient(b, p, f, du, volj, voli, c.slip, li, c.L);
            });
        });
        for (int a = 0; a < 9; ++a) c.L[a][i] += stdx::reduce(li[a]);
    });
}

// out = a_tau from vw_.tau for every active particle (the boundary copies' rows: the fluid's
// shear force on them per unit mass, as pass 2 gives it), plus the u_ij part of the odd-even
// term (27) of `in` with the law's tangent viscosity d tau / d gd (its L part stays in the
// momentum pass, from the stage's evaluation; docs/model.md §9.6).
template <class Grad>
void Solver::viscous_divergence(const Grad& grad, const Real* const in[3], Real* const out[3]) {
    const double h = kernel_.h;
    struct PairContext {
        Fields fd;
        const Real* tau[6];
        const Real* in[3];
        const Real* mu;
        Real* out[3];
        Grad grad;
        Real s2, eta2;
        bool stabilise;
        const Real* slip;
    } shared{fields(), {}, {in[0], in[1], in[2]}, vw_.mu_tangent.data(), {out[0], out[1], out[2]}, grad,
             static_cast<Real>(4.0 * h * h), static_cast<Real>(0.01 * h * h), cfg_.numerics.viscous_stabilisation,
             cfg_.basal.enabled() ? slip_.data() : nullptr};
    for (int a = 0; a < 6; ++a) shared.tau[a] = vw_.tau[a].data();
    parallel_for(ps_.size(), [&](std::size_t i) { out[0][i] = out[1][i] = out[2][i] = 0; });
    for_each_group_parallel([&](std::size_t i, PairCaches& cache) DEBRISFLOW_INLINE {
        const PairContext c = shared;
        const Fields& fd = c.fd;
        const Real voli = fd.volume[i], mui = c.mu[i];
        const Real ui[3] = {c.in[0][i], c.in[1][i], c.in[2][i]};
        Real ti[6];
        for (int a = 0; a < 6; ++a) ti[a] = c.tau[a][i];
        RealV fx = 0, fy = 0, fz = 0;
        for_each_pair_range(i, cache, [&](std::uint32_t begin, std::uint32_t end, Real qx, Real qy, Real qz) DEBRISFLOW_INLINE {
            simd::for_each_block(begin, end, [&](const auto& b) DEBRISFLOW_INLINE {
                const BlockPairs p = screen_block(b, qx, qy, qz, c.s2, fd.x, fd.y, fd.z, fd.fluid);
                if (stdx::none_of(p.m)) return;
                RealV f = simd::select(p.m, c.grad(simd::sqrt(p.r2)));
                if (c.slip) f *= RealV(1) - b.load(c.slip);
                // (tau_i + tau_j) . (x_i - x_j), stored as xx, yy, zz, xy, xz, yz
                const RealV sxx = ti[0] + b.load(c.tau[0]), syy = ti[1] + b.load(c.tau[1]),
                            szz = ti[2] + b.load(c.tau[2]), sxy = ti[3] + b.load(c.tau[3]),
                            sxz = ti[4] + b.load(c.tau[4]), syz = ti[5] + b.load(c.tau[5]);
                RealV px = sxx * p.dx + sxy * p.dy + sxz * p.dz;
                RealV py = sxy * p.dx + syy * p.dy + syz * p.dz;
                RealV pz = sxz * p.dx + syz * p.dy + szz * p.dz;
                if (c.stabilise) {  // (mu_i + mu_j) r^2 / (r^2 + eta^2) u_ij, viscous_stabilisation.hpp
                    const RealV k = (mui + b.load(c.mu)) * p.r2 / (p.r2 + c.eta2);
                    px += k * (ui[0] - b.load(c.in[0]));
                    py += k * (ui[1] - b.load(c.in[1]));
                    pz += k * (ui[2] - b.load(c.in[2]));
                }
                const RealV cj = f * b.load(fd.volume), ci = f * voli;
                fx += cj * px;
                fy += cj * py;
                fz += cj * pz;
                b.add_to(c.out[0], -(ci * px));
                b.add_to(c.out[1], -(ci * py));
                b.add_to(c.out[2], -(ci * pz));
            });
        });
        c.out[0][i] += stdx::reduce(fx);
        c.out[1][i] += stdx::reduce(fy);
        c.out[2][i] += stdx::reduce(fz);
    });
    const Real* rho = ps_.rho.data();
    parallel_for(ps_.size(), [&](std::size_t i) {
        const Real s = Real(1) / rho[i];
        for (int a = 0; a < 3; ++a) out[a][i] *= s;
    });
}

// The Jacobi preconditioner: 1 + s k_i, k_i an estimate of the diagonal of -a_tau. A unit
// velocity e at particle i alone gives its partners j the gradient V_i e (x) grad_j W_ji and i
// almost none (sum_j V_j grad W vanishes on a lattice), so
//   k_i = (2 V_i / rho_i) sum_j V_j mu_j e.P(e (x) g_ij) g_ij  ~  (10/9) (V_i / rho_i) sum_j V_j mu_j |g_ij|^2
// (P the symmetric deviatoric projection, e.P(e (x) g) g = |g|^2/2 + (e.g)^2/6, averaged over e),
// and the odd-even term's u_ij part its own diagonal, (1/rho_i) sum_j V_j (-F) (mu_t,i + mu_t,j) r^2/(r^2 + eta^2).
template <class Grad>
void Solver::viscous_diagonal(const Grad& grad, Real span) {
    const double h = kernel_.h;
    struct PairContext {
        Fields fd;
        const Real *mu, *mu_t;  // mu_eff (the shear stress), the tangent (the odd-even term)
        Real *diag, *laplacian;
        Grad grad;
        Real s2, eta2, stabilise;
        const Real* slip;
    } shared{fields(), mu_.data(), vw_.mu_tangent.data(), vw_.diag.data(),
             vw_.out[0].data(),  // scratch for the odd-even part's sum (out is free before the solve applies a_tau)
             grad, static_cast<Real>(4.0 * h * h),
             static_cast<Real>(0.01 * h * h), cfg_.numerics.viscous_stabilisation ? Real(1) : Real(0),
             cfg_.basal.enabled() ? slip_.data() : nullptr};
    parallel_for(ps_.size(), [&](std::size_t i) { shared.diag[i] = shared.laplacian[i] = 0; });
    for_each_group_parallel([&](std::size_t i, PairCaches& cache) DEBRISFLOW_INLINE {
        const PairContext c = shared;
        const Fields& fd = c.fd;
        const Real voli = fd.volume[i], mui = c.mu[i], mu_ti = c.mu_t[i];
        RealV di = 0, li = 0;
        for_each_pair_range(i, cache, [&](std::uint32_t begin, std::uint32_t end, Real qx, Real qy, Real qz) DEBRISFLOW_INLINE {
            simd::for_each_block(begin, end, [&](const auto& b) DEBRISFLOW_INLINE {
                const BlockPairs p = screen_block(b, qx, qy, qz, c.s2, fd.x, fd.y, fd.z, fd.fluid);
                if (stdx::none_of(p.m)) return;
                const RealV f = simd::select(p.m, c.grad(simd::sqrt(p.r2)));
                RealV g2 = f * f * p.r2;
                RealV k = -f * c.stabilise * p.r2 / (p.r2 + c.eta2);
                if (c.slip) {
                    const RealV keep = RealV(1) - b.load(c.slip);
                    g2 *= keep;
                    k *= keep;
                }
                const RealV volj = b.load(fd.volume), muj = b.load(c.mu);
                di += volj * muj * g2;
                b.add_to(c.diag, voli * mui * g2);
                const RealV mu_pair = mu_ti + b.load(c.mu_t);
                li += volj * mu_pair * k;
                b.add_to(c.laplacian, voli * mu_pair * k);
            });
        });
        c.diag[i] += stdx::reduce(di);
        c.laplacian[i] += stdx::reduce(li);
    });
    const Real* rho = ps_.rho.data();
    const Real* vol = vol_.data();
    parallel_for(n_fluid_, [&](std::size_t i) {
        shared.diag[i] = Real(1) + span / rho[i] * (Real(10.0 / 9.0) * vol[i] * shared.diag[i] + shared.laplacian[i]);
    });
}

void Solver::apply_viscous(Real* const in[3], Real* const out[3]) {
    if (mirrored_walls()) mirror_velocity(in, in);  // the copies' rows: the mirror of the fluid's
    const Real* const cin[3] = {in[0], in[1], in[2]};
    with_gradient([&](const auto& g) { viscous_gradient(g, cin); });
    parallel_for(active_.size(), [&](std::size_t k) {
        const std::size_t i = active_[k];
        double Li[9];
        for (int a = 0; a < 9; ++a) Li[a] = vw_.L[a][i];
        const SymTensor d = deviatoric_strain_rate(Li);
        const Real two_mu = Real(2) * mu_[i];
        vw_.tau[0][i] = two_mu * d.xx; vw_.tau[1][i] = two_mu * d.yy; vw_.tau[2][i] = two_mu * d.zz;
        vw_.tau[3][i] = two_mu * d.xy; vw_.tau[4][i] = two_mu * d.xz; vw_.tau[5][i] = two_mu * d.yz;
    });
    with_gradient([&](const auto& g) { viscous_divergence(g, cin, out); });
}

// The solve shared by both iterations: the preconditioner, the residual of x0 = b, the copies'
// reaction summed from the iterations' applications (a_tau is linear, so a_tau(x) = a_tau(b) +
// sum_k alpha_k a_tau(d_k): held in the copies' rows of r, which the iteration, over the fluid's
// rows, does not use), the momentum hand-back and the statistics.
void Solver::solve_viscous(Real span, bool body_forces) {
    const std::size_t nf = n_fluid_, n = ps_.size();
    ViscousWork& w = vw_;
    Real* v[3] = {ps_.vx.data(), ps_.vy.data(), ps_.vz.data()};
    const Real* mass = ps_.mass.data();
    auto is_free = [&](std::size_t i) { return !(i < held_.size() && held_[i]); };
    Real* in[3] = {w.in[0].data(), w.in[1].data(), w.in[2].data()};
    Real* out[3] = {w.out[0].data(), w.out[1].data(), w.out[2].data()};
    // the operator's input: the fluid rows set by the caller, the copies' rows 0 (at rest)
    parallel_for(n - nf, [&](std::size_t k) { w.in[0][nf + k] = w.in[1][nf + k] = w.in[2][nf + k] = 0; });

    with_gradient([&](const auto& g) { viscous_diagonal(g, span); });
    // x0 = b: r0 = b - (b - s a_tau(b)) = s a_tau(b)
    parallel_for(nf, [&](std::size_t i) {
        for (int a = 0; a < 3; ++a) w.in[a][i] = v[a][i];
    });
    apply_viscous(in, out);
    parallel_for(n - nf, [&](std::size_t k) {
        for (int a = 0; a < 3; ++a) w.r[a][nf + k] = w.out[a][nf + k];
    });
    const double b_norm = std::sqrt(parallel_sum(nf, sum_scratch_, [&](std::size_t i) {
        return double(mass[i]) * (double(v[0][i]) * v[0][i] + double(v[1][i]) * v[1][i] + double(v[2][i]) * v[2][i]);
    }));
    parallel_for(nf, [&](std::size_t i) {
        const Real keep = is_free(i) ? Real(1) : Real(0);
        for (int a = 0; a < 3; ++a) w.r[a][i] = keep * span * w.out[a][i];
    });
    const double target = cfg_.numerics.viscous_tolerance * b_norm;
    const int it = mirrored_walls() ? viscous_bicgstab(span, target, v) : viscous_cg(span, target, v);
    const double rr = parallel_sum(nf, sum_scratch_, [&](std::size_t i) {
        return double(mass[i]) * (double(w.r[0][i]) * w.r[0][i] + double(w.r[1][i]) * w.r[1][i] + double(w.r[2][i]) * w.r[2][i]);
    });
    // The pair forces of the solve are equal and opposite, so the exact solution keeps the fluid's
    // momentum sum m v = sum m b (plus the walls' shear); what the stopped iteration leaves,
    // sum m r, is handed back to the free particles evenly: the momentum balance then holds
    // exactly in a periodic box, not only to the tolerance.
    const double free_mass = parallel_sum(nf, sum_scratch_, [&](std::size_t i) { return is_free(i) ? double(mass[i]) : 0.0; });
    for (int a = 0; a < 3 && free_mass > 0.0; ++a) {
        const Real shift = static_cast<Real>(
            parallel_sum(nf, sum_scratch_, [&](std::size_t i) { return double(mass[i]) * w.r[a][i]; }) / free_mass);
        parallel_for(nf, [&](std::size_t i) {
            if (is_free(i)) v[a][i] += shift;
        });
    }
    if (body_forces)  // the shear force on the copies, for their bodies (29)
        parallel_for(n - nf, [&](std::size_t k) {
            ax_[nf + k] += w.r[0][nf + k];
            ay_[nf + k] += w.r[1][nf + k];
            az_[nf + k] += w.r[2][nf + k];
        });
    ++viscous_stats_.solves;
    viscous_stats_.iterations += static_cast<std::uint64_t>(it);
    viscous_stats_.last_iterations = it;
    viscous_stats_.last_residual = b_norm > 0.0 ? std::sqrt(rr) / b_norm : 0.0;
    if (std::sqrt(rr) > target) ++viscous_stats_.unconverged;
}

// out = A d = d - s a_tau(d) over the fluid's rows (held particles 0); the copies' rows of out
// keep a_tau(d), their share of the reaction.
void Solver::viscous_system(Real span, const RealArray* d) {
    const std::size_t nf = n_fluid_;
    ViscousWork& w = vw_;
    Real* in[3] = {w.in[0].data(), w.in[1].data(), w.in[2].data()};
    Real* out[3] = {w.out[0].data(), w.out[1].data(), w.out[2].data()};
    parallel_for(nf, [&](std::size_t i) {
        for (int a = 0; a < 3; ++a) w.in[a][i] = d[a][i];
    });
    apply_viscous(in, out);
    parallel_for(nf, [&](std::size_t i) {
        const Real keep = i < held_.size() && held_[i] ? Real(0) : Real(1);
        for (int a = 0; a < 3; ++a) w.out[a][i] = keep * (d[a][i] - span * w.out[a][i]);
    });
}

// The copies' reaction (held in w.r's copy rows) += coef a_tau(d), from the last application's
// copy rows of out: a_tau is linear, so the iterate's steps give the solution's reaction.
void Solver::add_reaction(Real coef) {
    const std::size_t nf = n_fluid_;
    ViscousWork& w = vw_;
    parallel_for(ps_.size() - nf, [&](std::size_t k) {
        for (int a = 0; a < 3; ++a) w.r[a][nf + k] += coef * w.out[a][nf + k];
    });
}

// sum_i m_i a_i . b_i over the fluid, in a fixed order
double Solver::mass_dot(const RealArray* a, const RealArray* b) {
    const Real* mass = ps_.mass.data();
    return parallel_sum(n_fluid_, sum_scratch_, [&](std::size_t i) {
        return double(mass[i]) * (double(a[0][i]) * b[0][i] + double(a[1][i]) * b[1][i] + double(a[2][i]) * b[2][i]);
    });
}

// Jacobi-preconditioned conjugate gradients in the mass-weighted inner product, from x = v = b
// with the residual w.r (solve_viscous()); the copies' reaction accumulates in w.r's copy rows.
int Solver::viscous_cg(Real span, double target, Real* const v[3]) {
    const std::size_t nf = n_fluid_;
    ViscousWork& w = vw_;
    parallel_for(nf, [&](std::size_t i) {
        for (int a = 0; a < 3; ++a) {
            w.z[a][i] = w.r[a][i] / w.diag[i];
            w.d[a][i] = w.z[a][i];
        }
    });
    double rz = mass_dot(w.r, w.z), rr = mass_dot(w.r, w.r);
    int it = 0;
    for (; it < cfg_.numerics.viscous_max_iterations && std::sqrt(rr) > target; ++it) {
        viscous_system(span, w.d);
        const double dq = mass_dot(w.d, w.out);
        if (!(dq > 0.0)) break;  // d = 0 (converged exactly) or lost positivity in single precision
        const Real alpha = static_cast<Real>(rz / dq);
        add_reaction(alpha);
        parallel_for(nf, [&](std::size_t i) {
            for (int a = 0; a < 3; ++a) {
                v[a][i] += alpha * w.d[a][i];
                w.r[a][i] -= alpha * w.out[a][i];
                w.z[a][i] = w.r[a][i] / w.diag[i];
            }
        });
        const double rz_next = mass_dot(w.r, w.z);
        rr = mass_dot(w.r, w.r);
        const Real beta = static_cast<Real>(rz_next / rz);
        rz = rz_next;
        parallel_for(nf, [&](std::size_t i) {
            for (int a = 0; a < 3; ++a) w.d[a][i] = w.z[a][i] + beta * w.d[a][i];
        });
    }
    return it;
}

// BiCGSTAB (van der Vorst 1992, SIAM J. Sci. Stat. Comput. 13:631, Algorithm 3), right
// preconditioned by the Jacobi diagonal: mirrored walls couple a fluid particle's gradient to
// the fluid at the copies' ghosts without the transposed coupling, so A is not symmetric. From
// x = v = b with the residual w.r; the shadow residual rhat = r0; p in w.d, A p in w.q, the
// preconditioned vectors in w.z, A z in w.out.
int Solver::viscous_bicgstab(Real span, double target, Real* const v[3]) {
    const std::size_t nf = n_fluid_;
    ViscousWork& w = vw_;
    parallel_for(nf, [&](std::size_t i) {
        for (int a = 0; a < 3; ++a) {
            w.rhat[a][i] = w.r[a][i];
            w.d[a][i] = w.r[a][i];
        }
    });
    double rho = mass_dot(w.rhat, w.r), rr = mass_dot(w.r, w.r);
    int it = 0;
    for (; it < cfg_.numerics.viscous_max_iterations && std::sqrt(rr) > target; ++it) {
        // z = M^-1 p, q = A z; x += alpha z, s = r - alpha q (into r)
        parallel_for(nf, [&](std::size_t i) {
            for (int a = 0; a < 3; ++a) w.z[a][i] = w.d[a][i] / w.diag[i];
        });
        viscous_system(span, w.z);
        const double rq = mass_dot(w.rhat, w.out);
        if (!(std::abs(rq) > 0.0)) break;  // breakdown (or r = 0)
        const Real alpha = static_cast<Real>(rho / rq);
        add_reaction(alpha);
        parallel_for(nf, [&](std::size_t i) {
            for (int a = 0; a < 3; ++a) {
                v[a][i] += alpha * w.z[a][i];
                w.q[a][i] = w.out[a][i];
                w.r[a][i] -= alpha * w.out[a][i];
            }
        });
        rr = mass_dot(w.r, w.r);
        if (std::sqrt(rr) <= target) {
            ++it;
            break;
        }
        // z = M^-1 s, t = A z (in out); omega = (t, s)/(t, t); x += omega z, r = s - omega t
        parallel_for(nf, [&](std::size_t i) {
            for (int a = 0; a < 3; ++a) w.z[a][i] = w.r[a][i] / w.diag[i];
        });
        viscous_system(span, w.z);
        const double tt = mass_dot(w.out, w.out);
        if (!(tt > 0.0)) break;
        const Real omega = static_cast<Real>(mass_dot(w.out, w.r) / tt);
        add_reaction(omega);
        parallel_for(nf, [&](std::size_t i) {
            for (int a = 0; a < 3; ++a) {
                v[a][i] += omega * w.z[a][i];
                w.r[a][i] -= omega * w.out[a][i];
            }
        });
        rr = mass_dot(w.r, w.r);
        const double rho_next = mass_dot(w.rhat, w.r);
        if (!(std::abs(rho_next) > 0.0) || omega == Real(0)) {
            ++it;
            break;
        }
        const Real beta = static_cast<Real>((rho_next / rho) * (double(alpha) / double(omega)));
        rho = rho_next;
        // p = r + beta (p - omega q)
        parallel_for(nf, [&](std::size_t i) {
            for (int a = 0; a < 3; ++a) w.d[a][i] = w.r[a][i] + beta * (w.d[a][i] - omega * w.q[a][i]);
        });
    }
    return it;
}

}  // namespace debrisflow
