// The solver's force passes (docs/model.md §§4-8): pass 1, continuity with density diffusion
// and the velocity gradient; the stress from the rheology; pass 2, momentum; pass 3, the
// basal traction of a free-slip bed. Solver::evaluate_passes() (solver.cpp) runs them in this
// order, with both kernels' gradients (explicit instantiations at the end).
#include "debrisflow/core/solver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "debrisflow/core/artificial_stress_monaghan.hpp"
#include "debrisflow/core/artificial_viscosity_monaghan.hpp"
#include "debrisflow/core/density_diffusion_fourtakas.hpp"
#include "debrisflow/core/density_diffusion_molteni.hpp"
#include "debrisflow/core/equation_of_state_tait.hpp"
#include "debrisflow/core/kernel_gradient_simd.hpp"
#include "debrisflow/core/parallel.hpp"
#include "debrisflow/core/simd.hpp"
#include "debrisflow/core/strain_rate.hpp"
#include "debrisflow/core/viscous_stabilisation.hpp"
#include "solver_pair_loops.hpp"

namespace debrisflow {

namespace {
using pair_loops::BlockPairs;
using pair_loops::screen_block;
using simd::RealV;
namespace stdx = simd::stdx;
}  // namespace

// The pair loops read their constants and array pointers from a private copy made per particle
// (PairContext below): the compiler then knows that the stores of the pair loop cannot change
// them and keeps them in registers. Read through the closure of the parallel loop, every one
// of them is reloaded after every store.

// Pass 1: continuity (with density diffusion) and the velocity gradient, for every active
// particle (update_stress() turns the gradient into the stress).
template <class Grad>
void Solver::pass_strain_and_continuity(const Grad& grad) {
    const double h = kernel_.h;
    const tait::Params eos{cfg_.rho0, cfg_.sound_speed};
    // Fourtakas hydrostatic correction: s = rho0 g.(x_j - x_i)/B = -(g rho0/B).(x_i - x_j).
    const double gb = cfg_.rho0 / eos.b();
    struct PairContext {
        Fields fd;
        Real* drho;
        Real* L[9];
        Grad grad;
        Real s2, eta2, diff_coef, gx, gy, gz, rho_ref;
        DensityDiffusion diffusion;
        const Real* slip;  // free-slip partners (basal friction) or null
        const Real* wall_u[3];  // mirrored walls: the copies' viscous velocities (fluid rows 0), or null
    } shared{fields(), drho_.data(), {}, grad,
             static_cast<Real>(4.0 * h * h),  // support^2
             static_cast<Real>(0.01 * h * h),
             static_cast<Real>(2.0 * cfg_.numerics.delta * h * cfg_.sound_speed),
             static_cast<Real>(cfg_.gravity[0] * gb), static_cast<Real>(cfg_.gravity[1] * gb),
             static_cast<Real>(cfg_.gravity[2] * gb), static_cast<Real>(cfg_.rho0),
             cfg_.numerics.delta > 0.0 ? cfg_.numerics.diffusion : DensityDiffusion::None,
             cfg_.basal.enabled() ? slip_.data() : nullptr,
             {mirrored_walls() ? wall_u_[0].data() : nullptr, mirrored_walls() ? wall_u_[1].data() : nullptr,
              mirrored_walls() ? wall_u_[2].data() : nullptr}};
    for (int a = 0; a < 9; ++a) shared.L[a] = l_[a].data();
    parallel_for(active_.size(), [&](std::size_t k) {
        const std::size_t i = active_[k];
        shared.drho[i] = 0;
        for (int a = 0; a < 9; ++a) shared.L[a][i] = 0;
    });
    std::atomic<std::uint64_t> pairs{0};

    for_each_group_parallel([&](std::size_t i, PairCaches& cache) DEBRISFLOW_INLINE {
        const PairContext c = shared;
        const Fields& fd = c.fd;
        std::uint64_t local_pairs = 0;
        constexpr bool fluid_i = true;  // only fluid particles scan (for_each_pair_range)
        const Real vxi = fd.vx[i], vyi = fd.vy[i], vzi = fd.vz[i], rhoi = fd.rho[i], voli = fd.volume[i];
        RealV dri = 0, li[9];
        for (auto& v : li) v = 0;
        for_each_pair_range(i, cache, [&](std::uint32_t begin, std::uint32_t end, Real qx, Real qy, Real qz) DEBRISFLOW_INLINE {
            simd::for_each_block(begin, end, [&](const auto& b) DEBRISFLOW_INLINE {
                const BlockPairs p = screen_block(b, qx, qy, qz, c.s2, fd.x, fd.y, fd.z, fd.fluid);
                if (stdx::none_of(p.m)) return;
                local_pairs += static_cast<std::uint64_t>(stdx::popcount(p.m));
                const RealV &dx = p.dx, &dy = p.dy, &dz = p.dz, &r2 = p.r2, &fluid_j = p.fluid_j;
                const RealV f = simd::select(p.m, c.grad(simd::sqrt(r2)));
                const RealV volj = b.load(fd.volume), rhoj = b.load(fd.rho);
                const RealV dux = vxi - b.load(fd.vx), duy = vyi - b.load(fd.vy), duz = vzi - b.load(fd.vz);
                const RealV fdot = f * (dux * dx + duy * dy + duz * dz);  // (u_i - u_j) . grad_i W
                RealV add_i = rhoi * volj * fdot, add_j = rhoj * voli * fdot;
                if (c.diffusion != DensityDiffusion::None) {
                    const RealV w = c.diff_coef * f * r2 / (r2 + c.eta2);
                    if (c.diffusion == DensityDiffusion::Fourtakas)
                        density_diffusion::add_fourtakas(add_i, add_j, w, rhoi, rhoj, voli, volj, fluid_i, fluid_j,
                                                         RealV(-(c.gx * dx + c.gy * dy + c.gz * dz)), c.rho_ref);
                    else
                        density_diffusion::add_molteni(add_i, add_j, w, rhoi, rhoj, voli, volj, fluid_i, fluid_j);
                }
                dri += add_i;
                b.add_to(c.drho, add_j);
                RealV du[3] = {dux, duy, duz};
                if (c.wall_u[0])  // the copies' mirrored velocity: the gradient's only (not continuity's)
                    for (int a = 0; a < 3; ++a) du[a] -= b.load(c.wall_u[a]);
                pair_loops::add_velocity_gradient(b, p, f, du, volj, voli, c.slip, li, c.L);
            });
        });
        c.drho[i] += stdx::reduce(dri);
        for (int a = 0; a < 9; ++a) c.L[a][i] += stdx::reduce(li[a]);
        pairs += local_pairs;
    });
    interactions_ += pairs.load();
}

// The rheology of every active particle: from L (the pass-1 sum) and its pressure, mu_eff and
// the stress sigma = tau - p I that the momentum pass uses; L is halved for pass 2.
void Solver::update_stress() {
    const ViscosityEvaluator viscosity(cfg_.rheology, cfg_.numerics.mu_max);
    const bool rate_limited = cfg_.numerics.viscous_limit == ViscousLimit::RateDependent;
    const bool implicit = implicit_viscosity();  // the shear stress left to solve_viscous()
    parallel_for(active_.size(), [&](std::size_t k) {
        const std::size_t i = active_[k];
        double Li[9];
        for (int a = 0; a < 9; ++a) {
            Li[a] = l_[a][i];
            l_[a][i] = static_cast<Real>(0.5 * Li[a]);  // pass 2 uses L/2 (see there)
        }
        const SymTensor d = deviatoric_strain_rate(Li);
        const double gd = strain_rate_magnitude(d);
        const ViscosityEvaluator::Result v = viscosity(gd, ps_.p[i]);
        const double mu = v.mu_eff;
        const Real two_mu = implicit ? Real(0) : static_cast<Real>(2.0 * mu);
        mu_[i] = static_cast<Real>(mu);
        if (implicit) vw_.mu_tangent[i] = static_cast<Real>(tangent_viscosity(viscosity, gd, ps_.p[i]));
        mu_dt_[i] = static_cast<Real>(rate_limited ? std::min(mu, v.rate_dependent) : mu);
        gd_[i] = static_cast<Real>(gd);
        // the stress sigma = tau - p I that the momentum pass uses
        const Real p = ps_.p[i];
        sxx_[i] = two_mu * d.xx - p; syy_[i] = two_mu * d.yy - p; szz_[i] = two_mu * d.zz - p;
        sxy_[i] = two_mu * d.xy; sxz_[i] = two_mu * d.xz; syz_[i] = two_mu * d.yz;
    });
}

// Pass 2: momentum. Fluid particles get their acceleration (with gravity); active boundary
// particles get the force of the fluid on them divided by their mass (the pair forces are
// equal and opposite, so summing m a over a body gives the fluid's force on it).
// The pair force on i per unit mass is m_j F/(rho_i rho_j) P_ij = V_j F P_ij / rho_i: the loop
// sums V_j F P_ij for both partners (no division per pair) and each particle's sum is divided by
// its own density afterwards.
template <class Grad>
void Solver::pass_momentum(const Grad& grad) {
    const double h = kernel_.h;
    struct PairContext {
        Fields fd;
        const Real *mu, *sxx, *syy, *szz, *sxy, *sxz, *syz;
        const Real* L[9];
        Real *ax, *ay, *az;
        Grad grad;
        Real s2, eta2, alpha_ch;
        bool stabilise;
        Real stabilise_du;  // 1; 0 where the implicit solve takes the odd-even term's u_ij part
        const Real *p, *slip;  // pressure; free-slip partners (basal friction) or null
        bool no_wall_tension;  // mDBC: a wall pair's pressure term never pulls (see below)
        Real epsilon, inv_w_dp;  // artificial stress (artificial_stress_monaghan.hpp); 1/W(dp)
    } shared{fields(),
             // The odd-even correction uses the rate-dependent viscosity only: the yield part of
             // mu_eff stands for a bounded stress and must not become a viscous Laplacian. Solved
             // implicitly, it takes the law's tangent viscosity (update_stress()).
             implicit_viscosity() ? vw_.mu_tangent.data() : mu_dt_.data(), sxx_.data(), syy_.data(), szz_.data(), sxy_.data(), sxz_.data(),
             syz_.data(), {}, ax_.data(), ay_.data(), az_.data(), grad,
             static_cast<Real>(4.0 * h * h),  // support^2
             static_cast<Real>(0.01 * h * h),
             static_cast<Real>(cfg_.numerics.artificial_viscosity * cfg_.sound_speed * h),
             cfg_.numerics.viscous_stabilisation, implicit_viscosity() ? Real(0) : Real(1), ps_.p.data(), cfg_.basal.enabled() ? slip_.data() : nullptr, mdbc_,
             static_cast<Real>(cfg_.numerics.artificial_stress), static_cast<Real>(1.0 / kernel_.w(cfg_.dp))};
    for (int a = 0; a < 9; ++a) shared.L[a] = l_[a].data();
    parallel_for(active_.size(), [&](std::size_t k) {
        const std::size_t i = active_[k];
        shared.ax[i] = shared.ay[i] = shared.az[i] = 0;
    });
    std::atomic<std::uint64_t> pairs{0};

    for_each_group_parallel([&](std::size_t i, PairCaches& cache) DEBRISFLOW_INLINE {
        const PairContext c = shared;
        const Fields& fd = c.fd;
        std::uint64_t local_pairs = 0;
        const Real vxi = fd.vx[i], vyi = fd.vy[i], vzi = fd.vz[i], rhoi = fd.rho[i], mui = c.mu[i];
        const Real voli = fd.volume[i];
        const Real sxx = c.sxx[i], syy = c.syy[i], szz = c.szz[i], sxy = c.sxy[i], sxz = c.sxz[i], syz = c.syz[i];
        const Real pi = c.p[i];
        const Real ri = artificial_stress::own_stress(pi, c.epsilon);
        Real li[9];
        for (int a = 0; a < 9; ++a) li[a] = c.L[a][i];
        RealV fx = 0, fy = 0, fz = 0;
        for_each_pair_range(i, cache, [&](std::uint32_t begin, std::uint32_t end, Real qx, Real qy, Real qz) DEBRISFLOW_INLINE {
            simd::for_each_block(begin, end, [&](const auto& b) DEBRISFLOW_INLINE {
                const BlockPairs p = screen_block(b, qx, qy, qz, c.s2, fd.x, fd.y, fd.z, fd.fluid);
                if (stdx::none_of(p.m)) return;
                local_pairs += static_cast<std::uint64_t>(stdx::popcount(p.m));
                const RealV &dx = p.dx, &dy = p.dy, &dz = p.dz, &r2 = p.r2;
                const RealV r = simd::sqrt(r2);
                const RealV f = simd::select(p.m, c.grad(r));
                const RealV dux = vxi - b.load(fd.vx), duy = vyi - b.load(fd.vy), duz = vzi - b.load(fd.vz);
                // (sigma_i + sigma_j) . grad W, sigma = tau - p I: the symmetric pressure term
                // -(p_i + p_j) grad W and the shear stress (tau_i + tau_j) . grad W
                RealV sum_xx = sxx + b.load(c.sxx), sum_yy = syy + b.load(c.syy), sum_zz = szz + b.load(c.szz);
                const RealV sum_xy = sxy + b.load(c.sxy), sum_xz = sxz + b.load(c.sxz), sum_yz = syz + b.load(c.syz);
                if (c.no_wall_tension) {
                    // mDBC: a wall pair's pressure is -max(0, p_i + p_j). The wall's density is the
                    // fluid's at the ghost node, so it does not rise to hold off a fluid particle in
                    // tension (the free surface's edge); -(p_i + p_j) < 0 would pull it into the wall
                    // (docs/model.md §8.1a).
                    const RealV pull = (RealV(1) - p.fluid_j) * stdx::min(RealV(0), RealV(pi) + b.load(c.p));
                    sum_xx += pull;
                    sum_yy += pull;
                    sum_zz += pull;
                }
                if (c.epsilon > 0) {  // artificial stress in tension (artificial_stress_monaghan.hpp)
                    const RealV r_sum = RealV(ri) + artificial_stress::own_stress(b.load(c.p), c.epsilon);
                    if (stdx::any_of(r_sum > Real(0))) {
                        const RealV as = artificial_stress::pair_stress(r_sum, c.grad.value(r), c.inv_w_dp);
                        sum_xx += as;
                        sum_yy += as;
                        sum_zz += as;
                    }
                }
                if (c.alpha_ch > 0) {  // artificial viscosity (artificial_viscosity_monaghan.hpp)
                    const RealV av = artificial_viscosity::pair_stress(dux * dx + duy * dy + duz * dz, r2, RealV(rhoi),
                                                                       b.load(fd.rho), c.alpha_ch, c.eta2);
                    sum_xx += av;
                    sum_yy += av;
                    sum_zz += av;
                }
                RealV px = sum_xx * dx + sum_xy * dy + sum_xz * dz;
                RealV py = sum_xy * dx + sum_yy * dy + sum_yz * dz;
                RealV pz = sum_xz * dx + sum_yz * dy + sum_zz * dz;
                if (c.stabilise) {  // odd-even correction (viscous_stabilisation.hpp); the arrays hold L/2
                    auto lsum = [&](int a) DEBRISFLOW_INLINE { return li[a] + b.load(c.L[a]); };
                    const viscous_stabilisation::Vec3<RealV> h{lsum(0) * dx + lsum(1) * dy + lsum(2) * dz,
                                                               lsum(3) * dx + lsum(4) * dy + lsum(5) * dz,
                                                               lsum(6) * dx + lsum(7) * dy + lsum(8) * dz};
                    const auto v = viscous_stabilisation::pair_term(
                        mui + b.load(c.mu), r2, c.eta2, {c.stabilise_du * dux, c.stabilise_du * duy, c.stabilise_du * duz}, h);
                    px += v.x;
                    py += v.y;
                    pz += v.z;
                }
                // across a free-slip bed the pair keeps its pressure term alone (written as a
                // correction after the full term, so the pairs without it round as before)
                if (c.slip) {
                    const RealV off = b.load(c.slip), iso = -(RealV(pi) + b.load(c.p));
                    px += off * (iso * dx - px);
                    py += off * (iso * dy - py);
                    pz += off * (iso * dz - pz);
                }
                // rho_i a_i += V_j F P, rho_j a_j -= V_i F P
                const RealV cj = f * b.load(fd.volume), ci = f * voli;
                fx += cj * px;
                fy += cj * py;
                fz += cj * pz;
                b.add_to(c.ax, -(ci * px));
                b.add_to(c.ay, -(ci * py));
                b.add_to(c.az, -(ci * pz));
            });
        });
        c.ax[i] += stdx::reduce(fx);
        c.ay[i] += stdx::reduce(fy);
        c.az[i] += stdx::reduce(fz);
        pairs += local_pairs;
    });
    interactions_ += pairs.load();
    const Real gx = static_cast<Real>(cfg_.gravity[0]), gy = static_cast<Real>(cfg_.gravity[1]),
               gz = static_cast<Real>(cfg_.gravity[2]);
    const Kind* kind = ps_.kind.data();
    const Real* rho = ps_.rho.data();
    parallel_for(active_.size(), [&](std::size_t k) {
        const std::size_t i = active_[k];
        const Real s = Real(1) / rho[i];
        shared.ax[i] *= s;
        shared.ay[i] *= s;
        shared.az[i] *= s;
        if (kind[i] != Kind::Fluid) return;
        shared.ax[i] += gx;
        shared.ay[i] += gy;
        shared.az[i] += gz;
    });
}

// Pass 3 (basal friction on): the traction of the free-slip bed on the fluid next to it,
// docs/model.md §8.7. Loop 1, per fluid particle, from the bed's boundary copies in its support:
// G = grad c, c = sum V_j W_ij (the smoothed bed indicator), the bed normal n = -G / |G|, the
// bed's normal push N_i = -V_i (sum_j V_j (p_i + p_j) grad W) . n and the distance from the bed's
// centres (BedContact). Loop 2: the particle's share of the bed area dp^2 under its column,
// A_i = dp^2 |G_i| / sum_column |G_k| (the shares of a column add to 1), the normal stress
// sigma = N_i / A_i, the bed law's tau_b (Voellmy's, basal_friction_voellmy.hpp, its Coulomb part
// fading below 1 mm/s so that a layer at rest is not pushed to and fro by an explicit step; or
// the bulk law's, basal_friction_rheology.hpp), and the acceleration
//   a = -(tau_b A_i / m_i) u_t / |u_t|.
void Solver::pass_basal_friction() {
    const double dp = cfg_.dp, s2 = 4.0 * kernel_.h * kernel_.h;
    const double g = std::sqrt(cfg_.gravity[0] * cfg_.gravity[0] + cfg_.gravity[1] * cfg_.gravity[1] +
                               cfg_.gravity[2] * cfg_.gravity[2]);
    const voellmy::Params law = cfg_.basal.voellmy;
    const double rho0 = cfg_.rho0;
    const auto nf = static_cast<std::uint32_t>(n_fluid_);
    const Real *x = ps_.x.data(), *y = ps_.y.data(), *z = ps_.z.data();
    for (RealArray& f : basal_force_) f.assign(n_fluid_, 0);
    basal_body_.assign(n_fluid_, 0);
    basal_near_.assign(n_fluid_, BedContact{});
    // particle i's velocity along the bed of normal n: (tx, ty, tz, |t|)
    auto along_bed = [&](std::size_t i, double nx, double ny, double nz) {
        const double vx = ps_.vx[i], vy = ps_.vy[i], vz = ps_.vz[i];
        const double un = vx * nx + vy * ny + vz * nz;
        const double tx = vx - un * nx, ty = vy - un * ny, tz = vz - un * nz;
        return std::array<double, 4>{tx, ty, tz, std::sqrt(tx * tx + ty * ty + tz * tz)};
    };
    // the traction -a t on i (a per unit slip velocity), its reaction on the bed kept for the bodies
    auto apply = [&](std::size_t i, double a, const std::array<double, 4>& t) {
        ax_[i] -= static_cast<Real>(a * t[0]);
        ay_[i] -= static_cast<Real>(a * t[1]);
        az_[i] -= static_cast<Real>(a * t[2]);
        const double m = ps_.mass[i];
        basal_force_[0][i] = static_cast<Real>(m * a * t[0]);  // on the bed: along the flow
        basal_force_[1][i] = static_cast<Real>(m * a * t[1]);
        basal_force_[2][i] = static_cast<Real>(m * a * t[2]);
    };
    parallel_blocks(n_fluid_, 256, [&](std::size_t i0, std::size_t i1) {
        NeighbourSearch::RowCache cache;
        for (std::size_t i = i0; i < i1; ++i) {
            double gx = 0, gy = 0, gz = 0, near2 = 1e300, nx0 = 0, ny0 = 0, nz0 = 0;
            double px = 0, py = 0, pz = 0;  // sum of V_j (p_i + p_j) grad W: the bed's push on i, over -V_i
            const double pi = ps_.p[i];
            std::uint16_t near_body = 0;
            wall_search_.for_each_range_at(search_.cell_coords(search_.cell_of_point(i)), x[i], y[i], z[i], cache,
                                           [&](std::uint32_t b, std::uint32_t e, Real qx, Real qy, Real qz) {
                                               for (std::uint32_t jj = b; jj < e; ++jj) {
                                                   const std::size_t j = nf + jj;
                                                   if (slip_[j] == 0) continue;
                                                   const double dx = qx - x[j], dy = qy - y[j], dz = qz - z[j];
                                                   const double r2 = dx * dx + dy * dy + dz * dz;
                                                   if (r2 >= s2) continue;
                                                   const double f = vol_[j] * kernel_.grad_factor(std::sqrt(r2));
                                                   gx += f * dx;
                                                   gy += f * dy;
                                                   gz += f * dz;
                                                   const double fp = f * (pi + ps_.p[j]);
                                                   px += fp * dx;
                                                   py += fp * dy;
                                                   pz += fp * dz;
                                                   if (r2 < near2) {
                                                       near2 = r2;
                                                       nx0 = dx;
                                                       ny0 = dy;
                                                       nz0 = dz;
                                                       near_body = ps_.body[j];
                                                   }
                                               }
                                           });
            const double gn = std::sqrt(gx * gx + gy * gy + gz * gz);
            if (!(gn > 0)) continue;
            const double nx = -gx / gn, ny = -gy / gn, nz = -gz / gn;  // out of the bed
            const double distance = nx0 * nx + ny0 * ny + nz0 * nz;  // from the no-slip plane (the bed's centres)
            // applied in the second loop, once the columns' shares are known
            basal_near_[i] = {gn, nx, ny, nz, -vol_[i] * (px * nx + py * ny + pz * nz), distance};
            basal_body_[i] = near_body;
        }
    });
    // The traction: particle i takes the share
    // |G_i| / sum |G_k| of the bed area dp^2 under its column, the sum over the fluid within
    // the support whose offset from i across the bed normal is below dp/2 (i included): the
    // shares of a column add to 1 whatever its particles' heights (a thin layer held off the
    // bed by the boundary's repulsion keeps the whole traction; over a flat bed lattice the
    // shares are those of K).
    const double half2 = 0.25 * dp * dp;
    parallel_blocks(n_fluid_, 256, [&](std::size_t i0, std::size_t i1) {
        NeighbourSearch::RowCache cache;
        for (std::size_t i = i0; i < i1; ++i) {
            const BedContact& b = basal_near_[i];
            if (!(b.grad > 0)) continue;
            const double nx = b.nx, ny = b.ny, nz = b.nz;
            const auto t = along_bed(i, nx, ny, nz);
            const double speed = t[3];
            if (!(speed > 0)) continue;
            double column = 0;
            search_.for_each_range_at(search_.cell_coords(search_.cell_of_point(i)), x[i], y[i], z[i], cache,
                                      [&](std::uint32_t jb, std::uint32_t je, Real qx, Real qy, Real qz) {
                                          for (std::uint32_t k = jb; k < je; ++k) {
                                              const double gk = basal_near_[k].grad;
                                              if (!(gk > 0)) continue;
                                              const double dx = x[k] - qx, dy = y[k] - qy, dz = z[k] - qz;
                                              const double r2 = dx * dx + dy * dy + dz * dz;
                                              if (r2 >= s2) continue;
                                              const double along = dx * nx + dy * ny + dz * nz;
                                              if (r2 - along * along < half2) column += gk;
                                          }
                                      });
            const double area = dp * dp * b.grad / column;  // i's share of the bed under its column
            // the normal stress the bed carries under i: its push N_i over that area (so that the
            // yield's friction is sin(phi) N_i exactly)
            const double sigma_bed = std::max(0.0, b.push) / area;
            double tau;
            if (cfg_.basal.law == BasalFriction::Law::Rheology) {
                tau = bed_rheology::bed_shear_stress(cfg_.rheology, cfg_.numerics.mu_max, sigma_bed, speed, std::max(b.distance, 0.5 * dp));
            } else {
                const double fade = 1.0 - std::exp(-speed / 1e-3);  // on the Coulomb part
                tau = voellmy::bed_shear_stress(law, sigma_bed * fade, speed, rho0, g);
            }
            apply(i, tau * area / ps_.mass[i] / speed, t);
        }
    });
}

template void Solver::pass_strain_and_continuity(const simd::WendlandC2Gradient&);
template void Solver::pass_strain_and_continuity(const simd::CubicSplineGradient&);
template void Solver::pass_momentum(const simd::WendlandC2Gradient&);
template void Solver::pass_momentum(const simd::CubicSplineGradient&);

}  // namespace debrisflow
