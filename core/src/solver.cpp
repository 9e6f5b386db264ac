#include "debrisflow/core/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

#include "debrisflow/core/boundary_density_floor.hpp"
#include "debrisflow/core/boundary_mdbc.hpp"
#include "debrisflow/core/equation_of_state_tait.hpp"
#include "debrisflow/core/parallel.hpp"
#include "debrisflow/core/kernel_gradient_simd.hpp"
#include "debrisflow/core/simd.hpp"
#include "solver_pair_loops.hpp"

namespace debrisflow {

namespace {

// The density after dt from rho_start at the rate drho evaluated at density rho_at: the (1,1)
// Padé form of rho_start exp(-eps), eps = -drho dt / rho_at (docs/model.md (32), (31a)).
inline Real pade_density(Real rho_start, Real drho, Real rho_at, Real dt) {
    const Real eps = -drho / rho_at * dt;
    return rho_start * (Real(2) - eps) / (Real(2) + eps);
}

// The skin of the boundary selection (Solver::sort_and_bin): a quarter of the support.
double skin(const SolverConfig& c) { return 0.5 * c.h(); }

// Boundary particles within this distance of a fluid particle at the start of a step are
// active: the support plus the largest predictor drift, 0.5 dt |v| <= 0.5 cfl h (the acoustic
// limit dt <= cfl h / (Cs + |v|) bounds it whatever the speed).
double active_reach(const SolverConfig& c) { return 2.0 * c.h() + 0.5 * c.numerics.cfl * c.h() * 1.01; }

std::string describe_particle(const ParticleSet& ps, std::size_t i) {
    std::ostringstream s;
    s << "particle " << ps.id[i] << " at (" << ps.x[i] << ", " << ps.y[i] << ", " << ps.z[i] << ") with velocity ("
      << ps.vx[i] << ", " << ps.vy[i] << ", " << ps.vz[i] << ") and density " << ps.rho[i];
    return s.str();
}

}  // namespace

const ChoiceRegistry<ViscousLimit>& viscous_limits() {
    static const ChoiceRegistry<ViscousLimit> r(
        "viscous limit",
        {{"rate_dependent", ViscousLimit::RateDependent,
          "the viscous time-step limit uses the rate-dependent part of mu_eff (docs/model.md §9.1)"},
         {"apparent", ViscousLimit::Apparent, "the viscous time-step limit uses the whole apparent viscosity mu_eff"}});
    return r;
}

const ChoiceRegistry<ViscousIntegration>& viscous_integrations() {
    static const ChoiceRegistry<ViscousIntegration> r(
        "viscous integration",
        {{"explicit", ViscousIntegration::Explicit,
          "the shear stress in the momentum pass, with the pressure (docs/model.md §9)"},
         {"implicit", ViscousIntegration::Implicit,
          "the shear stress by backward Euler in the velocities, mu_eff frozen at each stage: a symmetric "
          "positive definite system per stage, solved by preconditioned conjugate gradients (BiCGSTAB with mirrored "
          "walls; docs/model.md §9.6)"}});
    return r;
}

const ChoiceRegistry<Integrator>& integrators() {
    static const ChoiceRegistry<Integrator> r(
        "integrator",
        {{"symplectic", Integrator::Symplectic,
          "symplectic position-Verlet predictor-corrector, two force evaluations per step (docs/model.md §9)"},
         {"leapfrog", Integrator::Leapfrog,
          "staggered leapfrog, one force evaluation per step: about half the cost per step at the same time step "
          "(docs/model.md §9.5)"}});
    return r;
}

const ChoiceRegistry<BoundaryModel>& boundary_models() {
    static const ChoiceRegistry<BoundaryModel> r(
        "boundary",
        {{"dbc", BoundaryModel::Dbc,
          "dynamic boundary particles: density by continuity, compressed by the fluid (Crespo et al. 2007; "
          "docs/model.md §8.1)"},
         {"mdbc", BoundaryModel::Mdbc,
          "modified dynamic boundary: density of the fluid at a ghost node mirrored across the wall "
          "(English et al. 2021; docs/model.md §8.1a)"}});
    return r;
}

const ChoiceRegistry<WallVelocity>& wall_velocities() {
    static const ChoiceRegistry<WallVelocity> r(
        "wall velocity",
        {{"at_rest", WallVelocity::AtRest,
          "the boundary particles at rest in the viscous terms: the no-slip plane through the outer layer's centres "
          "(docs/model.md §8.1)"},
         {"mirrored", WallVelocity::Mirrored,
          "the boundary particles take the mirror image of the fluid's velocity at their ghost nodes in the viscous "
          "terms: the no-slip plane on the boundary surface (Adami et al. 2012; needs viscous_integration = "
          "\"implicit\"; docs/model.md §8.1b)"}});
    return r;
}

namespace {

// (33b)'s reference S: dp^6 sum |grad W|^2 over the half lattice c >= 1 of spacing dp, i.e. what
// a wall particle under fluid at rest on the lattice sums (Solver::wall_contact()).
double half_lattice_coupling(const Kernel& kernel, double dp) {
    const int n = static_cast<int>(std::ceil(2.0 * kernel.h / dp));
    const double dp6 = std::pow(dp, 6);
    double sum = 0.0;
    for (int a = -n; a <= n; ++a)
        for (int b = -n; b <= n; ++b)
            for (int c = 1; c <= n; ++c) {
                const double r = dp * std::sqrt(double(a * a + b * b + c * c));
                const double g = kernel.grad_factor(r) * r;
                sum += dp6 * g * g;  // (the terms as the figures of docs/verification.md were summed)
            }
    return sum;
}

}  // namespace

Solver::Solver(const SolverConfig& config, ParticleSet particles, int body_count)
    : cfg_(config), static_(config.domain, active_reach(config), particles),
      // cells one support wide: a pair that comes within the support only through the predictor's
      // drift from two cells apart is not visited (q > 1.8 at cfl 0.2, F below 1e-3 of its peak;
      // docs/model.md §1); cells 2h + cfl h wide would visit it at 20% more candidates (measured)
      search_(config.domain, 2.0 * config.h()), wall_search_(config.domain, 2.0 * config.h()), body_count_(body_count) {
    kernel_.type = cfg_.numerics.kernel;
    kernel_.h = cfg_.h();
    if (!(cfg_.dp > 0.0)) throw std::invalid_argument("solver: dp must be positive");
    if (!(cfg_.sound_speed > 0.0)) throw std::invalid_argument("solver: sound speed must be positive");
    coupling_ref_ = half_lattice_coupling(kernel_, cfg_.dp);
    // the ghost nodes once the configuration is known to be valid
    mdbc_ = cfg_.numerics.boundary == BoundaryModel::Mdbc;
    if (mirrored_walls() && !implicit_viscosity())
        throw std::invalid_argument("solver: numerics.wall_velocity = mirrored needs viscous_integration = implicit");
    if (mdbc_ || mirrored_walls()) {
        const auto& g = cfg_.gravity;
        const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        static_.compute_ghosts(kernel_, cfg_.dp, cfg_.rho0,
                               gn > 0 ? std::array<double, 3>{-g[0] / gn, -g[1] / gn, -g[2] / gn} : std::array<double, 3>{0, 0, 1});
    }
    for (std::size_t k = 0; k < static_.size(); ++k)
        if (static_.body[k] >= body_count) throw std::invalid_argument("solver: boundary particle with body id beyond body_count");
    // the moving particles: the fluid, in its order (the boundary lives in static_)
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.kind[i] == Kind::Fluid) keep_.push_back(static_cast<std::uint32_t>(i));
    particles.permute(keep_);  // a scratch of its own: the arrays of every particle are freed here
    ps_ = std::move(particles);
    n_fluid_ = ps_.size();
    origin_.assign(ps_.size(), kFluidOrigin);
    resize_work_arrays();
    body_force_.assign(static_cast<std::size_t>(body_count), {0.0, 0.0, 0.0});
    slip_body_.assign(static_cast<std::size_t>(body_count), 0);
    for (int b : cfg_.basal.bodies) {
        if (b < 0 || b >= body_count) throw std::invalid_argument("solver: basal friction on a body id beyond body_count");
        slip_body_[static_cast<std::size_t>(b)] = 1;
    }
    if (cfg_.basal.enabled()) {
        if (cfg_.basal.law == BasalFriction::Law::Voellmy && (!(cfg_.basal.voellmy.xi > 0) || !(cfg_.basal.voellmy.mu >= 0)))
            throw std::invalid_argument("solver: Voellmy friction needs xi > 0 and mu >= 0");
    }
    update_pressure();
}

template <class Self>
auto Solver::work_arrays(Self& s) {
    using Array = std::conditional_t<std::is_const_v<Self>, const RealArray, RealArray>;
    std::vector<Array*> v{&s.x0_,  &s.y0_,  &s.z0_,  &s.vx0_, &s.vy0_, &s.vz0_, &s.rho0_, &s.ax_,
                          &s.ay_,  &s.az_,  &s.drho_, &s.sxx_, &s.syy_, &s.szz_, &s.sxy_,  &s.sxz_,
                          &s.syz_, &s.mu_,  &s.gd_,  &s.mu_dt_, &s.vol_, &s.fluid_, &s.slip_};
    for (auto& l : s.l_) v.push_back(&l);
    return v;
}

void Solver::resize_work_arrays() {
    const std::size_t n = ps_.size();
    for (RealArray* v : work_arrays(*this)) v->resize(n, 0);
    if (implicit_viscosity()) ViscousWork::for_each(vw_, [&](RealArray& a) { a.resize(n, 0); });
    if (mirrored_walls())
        for (RealArray& a : wall_u_) a.resize(n, 0);
}

// The copies of boundary particles (the particle set's tail) leave it; their density went back
// to the static store at the end of the last step (write_back_boundary()).
void Solver::drop_boundary_copies() {
    ps_.for_each_field([&](const FieldInfo&, auto& a) { a.resize(n_fluid_); });
}

void Solver::add_fluid(const ParticleSet& fluid) {
    for (std::size_t i = 0; i < fluid.size(); ++i)
        if (fluid.kind[i] != Kind::Fluid) throw std::invalid_argument("solver: add_fluid with a boundary particle");
    if (fluid.size() == 0) return;
    drop_boundary_copies();  // their densities went back to the store at the end of the step
    const std::size_t before = ps_.size();
    ps_.append(fluid);
    for (RealArray* a : {&mu_, &gd_}) {  // the outputs: the fluid's values, 0 for the new particles
        a->resize(before);
        a->resize(ps_.size(), 0);
    }
    const tait::Params eos{cfg_.rho0, cfg_.sound_speed};
    for (std::size_t i = n_fluid_; i < ps_.size(); ++i) ps_.p[i] = static_cast<Real>(tait::pressure(ps_.rho[i], eos));
    n_fluid_ = ps_.size();
    origin_.assign(n_fluid_, kFluidOrigin);
    injected_mass_ += fluid.total_mass();
    selection_drift_ = std::numeric_limits<double>::infinity();  // their boundary too
}

// Open boundaries: fluid particles outside the domain along a non-periodic axis leave the run.
void Solver::remove_outflow() {
    if (!cfg_.domain.outflow) return;
    const Domain& dom = cfg_.domain;
    auto outside = [&](std::size_t i) {
        const Real v[3] = {ps_.x[i], ps_.y[i], ps_.z[i]};
        for (int a = 0; a < 3; ++a)
            if (!dom.periodic[a] && (v[a] < dom.lo[a] || v[a] > dom.hi[a])) return true;
        return false;
    };
    const double any = parallel_max(ps_.size(), -1.0, [&](std::size_t i) { return outside(i) ? 1.0 : -1.0; });
    if (any < 0) return;
    keep_.clear();
    for (std::size_t i = 0; i < ps_.size(); ++i) {
        if (outside(i)) outflow_mass_ += ps_.mass[i];
        else keep_.push_back(static_cast<std::uint32_t>(i));
    }
    ps_.permute(keep_, permute_scratch_);
    n_fluid_ = ps_.size();
}

// The particle set of a step: the fluid [0, nf), sorted by the cells of search_, then copies of
// the boundary particles within active_reach() of it [nf, n) (StaticBoundary::select()), sorted
// by the cells of wall_search_, a grid on the same lattice. Every one of them is active: a copy
// has fluid within reach, the rest of the boundary is not touched.
void Solver::sort_and_bin() {
    drop_boundary_copies();
    remove_outflow();
    const std::size_t nf = ps_.size();
    ps_.permute(search_.sort_order(ps_.x.data(), ps_.y.data(), ps_.z.data(), nf), permute_scratch_);
    search_.build(ps_.x.data(), ps_.y.data(), ps_.z.data(), nf);
    // The copies: the boundary particles within the reach of the fluid and a skin, selected
    // again once the fluid may have moved by the skin since the last selection (a bound: the sum
    // over the steps of dt max |u|), and then put in the order of their own grid.
    const bool reselect = selection_drift_ >= skin(cfg_);
    if (reselect) {
        static_.select(ps_.x.data(), ps_.y.data(), ps_.z.data(), nf, active_reach(cfg_) + skin(cfg_), selected_);
        selection_drift_ = 0;
    }
    const std::size_t nw = selected_.size(), n = nf + nw;
    if (reselect || wall_order_.size() != nw) {
        RealArray &wx = permute_scratch_.real, &wy = wall_scratch_[0], &wz = wall_scratch_[1];
        for (RealArray* a : {&wx, &wy, &wz}) a->resize(nw);
        parallel_for(nw, [&](std::size_t k) {
            wx[k] = static_.x[selected_[k]];
            wy[k] = static_.y[selected_[k]];
            wz[k] = static_.z[selected_[k]];
        });
        wall_order_ = wall_search_.sort_order(wx.data(), wy.data(), wz.data(), nw);
    }
    const auto& order = wall_order_;
    ps_.for_each_field([&](const FieldInfo&, auto& a) { a.resize(n); });
    origin_.resize(n);
    const tait::Params eos{cfg_.rho0, cfg_.sound_speed};
    parallel_for(n, [&](std::size_t i) {
        if (i < nf) {
            origin_[i] = kFluidOrigin;
            return;
        }
        const std::uint32_t k = selected_[order[i - nf]];
        ps_.x[i] = static_.x[k];
        ps_.y[i] = static_.y[k];
        ps_.z[i] = static_.z[k];
        ps_.vx[i] = ps_.vy[i] = ps_.vz[i] = 0;
        ps_.rho[i] = static_.rho[k];
        ps_.p[i] = static_cast<Real>(tait::pressure(static_.rho[k], eos));
        ps_.mass[i] = static_.mass[k];
        ps_.kind[i] = Kind::Boundary;
        ps_.body[i] = static_.body[k];
        ps_.id[i] = static_.id[k];
        for (std::size_t f = 0; f < ps_.extra.size(); ++f) ps_.extra[f].values[i] = static_.extra[f].values[k];
        origin_[i] = k;
    });
    if (reselect || !wall_grid_built_) wall_search_.build(ps_.x.data() + nf, ps_.y.data() + nf, ps_.z.data() + nf, nw);
    // a resumed run's grid scans the window the uninterrupted run's kept grid would (BoundarySelection)
    if (!reselect && restored_wall_drift_ >= 0) wall_search_.set_drift(restored_wall_drift_);
    restored_wall_drift_ = -1;
    wall_grid_built_ = true;
    resize_work_arrays();
    active_.resize(n);
    colour_groups();
    const Kind* kind = ps_.kind.data();
    parallel_for(n, [&](std::size_t i) { fluid_[i] = kind[i] == Kind::Fluid ? Real(1) : Real(0); });
    if (cfg_.basal.enabled())
        parallel_for(n, [&](std::size_t i) {
            slip_[i] = kind[i] == Kind::Boundary && slip_body_[ps_.body[i]] ? Real(1) : Real(0);
        });
    held_.assign(holds_.empty() ? 0 : nf, 0);
    for (const InletHold& h : holds_)
        parallel_for(held_.size(), [&](std::size_t i) {
            if (ps_.id[i] >= h.id_begin && ps_.id[i] < h.id_end &&
                h.normal[0] * ps_.x[i] + h.normal[1] * ps_.y[i] + h.normal[2] * ps_.z[i] < h.offset &&
                std::abs(h.normal[0] * ps_.vx[i] + h.normal[1] * ps_.vy[i] + h.normal[2] * ps_.vz[i] - h.speed) <= 1e-4 * h.speed &&
                ps_.rho[i] < 1.01 * cfg_.rho0)
                held_[i] = 1;
        });
}

// The copies' densities after the step go back to the static store.
void Solver::write_back_boundary() {
    for (std::size_t i = n_fluid_; i < ps_.size(); ++i) static_.set_density(origin_[i], ps_.rho[i]);
}

void Solver::update_pressure() {
    const tait::Params eos{cfg_.rho0, cfg_.sound_speed};
    parallel_for(ps_.size(), [&](std::size_t i) { ps_.p[i] = static_cast<Real>(tait::pressure(ps_.rho[i], eos)); });
}

Solver::Fields Solver::fields() const {
    return {ps_.x.data(),  ps_.y.data(),   ps_.z.data(), ps_.vx.data(), ps_.vy.data(), ps_.vz.data(),
            ps_.rho.data(), vol_.data(),  fluid_.data(), ps_.kind.data()};
}

// Both passes visit every pair once (half stencil) and add its contribution to both
// particles. The active particles are cut along one axis into groups of whole cell slabs;
// groups of one colour (every other group) never write to the same particle, so they run in
// parallel, the colours one after the other. Along the half stencil's forward axis (y or z) a
// pair partner lies in the particle's slab or the next one, so groups one slab thick suffice;
// along x (rows run along x, it cannot be the forward axis) partners lie on either side and
// groups are at least two slabs thick. Every particle is written by at most one group of each
// colour, and the groups do not depend on the thread count, so it receives its contributions
// in the same order whatever that is. The axis is the one along which the active particles
// occupy the most slabs (a flow on terrain: along the flow, not through its depth), and the
// groups hold about equal numbers of particles, so the threads get even shares. (Blocks cut
// along two axes, tried, were no faster.)
namespace {

struct AxisGroups {
    std::vector<std::uint32_t> of_slab;  // group of each cell slab
    std::uint32_t count = 1;
    bool odd_ring = false;  // periodic with an odd count: the last group touches the first
    int colour(std::uint32_t g) const { return odd_ring && g == count - 1 ? 2 : static_cast<int>(g % 2); }
};

// Consecutive slabs into about `aim` groups of equal particle counts, each at least min_thick
// slabs thick.
AxisGroups group_slabs(const std::vector<std::uint32_t>& per_slab, std::size_t aim, std::size_t min_thick,
                       bool periodic) {
    AxisGroups out;
    const std::size_t ns = per_slab.size();
    std::size_t total = 0;
    for (std::uint32_t c : per_slab) total += c;
    const std::size_t target = std::max<std::size_t>(1, total / aim);
    out.of_slab.resize(ns);
    std::uint32_t g = 0;
    std::size_t filled = 0, thick = 0;
    for (std::size_t s = 0; s < ns; ++s) {
        out.of_slab[s] = g;
        filled += per_slab[s];
        ++thick;
        if (filled >= target && thick >= min_thick && ns - 1 - s >= min_thick) {  // the rest makes a group
            ++g;
            filled = 0;
            thick = 0;
        }
    }
    out.count = g + 1;
    out.odd_ring = periodic && out.count > 1 && out.count % 2 == 1;
    return out;
}

}  // namespace

void Solver::colour_groups() {
    // Every particle is active and in cell order in its grid (search_: the fluid from 0,
    // wall_search_: the boundary copies from n_fluid_): count them per occupied cell, then per
    // slab along each axis.
    const auto nc = search_.cells_per_axis();
    for (int a = 0; a < 3; ++a) per_slab_[a].assign(static_cast<std::size_t>(nc[a]), 0);
    auto for_each_cell = [&](const auto& f) {  // f(cell coordinates, first, end) in both grids
        for (std::uint32_t c = 0; c < search_.cell_count(); ++c)
            f(search_.cell_coords(c), search_.cell_begin(c), search_.cell_end(c));
        const auto base = static_cast<std::uint32_t>(n_fluid_);
        for (std::uint32_t c = 0; c < wall_search_.cell_count(); ++c)
            f(wall_search_.cell_coords(c), base + wall_search_.cell_begin(c), base + wall_search_.cell_end(c));
    };
    for_each_cell([&](const std::array<int, 3>& k, std::uint32_t b, std::uint32_t e) {
        for (int a = 0; a < 3; ++a) per_slab_[a][static_cast<std::size_t>(k[a])] += e - b;
    });
    std::array<std::size_t, 3> occupied{};
    for (int a = 0; a < 3; ++a)
        occupied[a] = static_cast<std::size_t>(
            std::count_if(per_slab_[a].begin(), per_slab_[a].end(), [](std::uint32_t c) { return c > 0; }));
    int axis = 2;  // ties: z, then y, then x
    for (int a = 1; a >= 0; --a)
        if (occupied[a] > occupied[axis]) axis = a;
    constexpr std::size_t kGroups = 64;  // the aim; fewer where the axis has fewer slabs
    search_.set_forward_axis(axis == 0 ? 2 : axis);
    wall_search_.set_forward_axis(axis == 0 ? 2 : axis);
    // A fluid particle writes to the fluid partners of its half stencil (its slab and the next)
    // and to the boundary partners of its whole stencil (the slabs on either side): groups of one
    // colour must be two slabs apart, so groups are at least two slabs thick.
    const AxisGroups groups = group_slabs(per_slab_[axis], kGroups, 2, cfg_.domain.periodic[axis]);
    // stable counting sort of the particles by group, a cell at a time (storage order within a
    // group: its fluid, then its boundary copies)
    std::vector<std::size_t> start(groups.count + 1, 0);
    for (int a = 0; a < nc[axis]; ++a) start[groups.of_slab[static_cast<std::size_t>(a)] + 1] += per_slab_[axis][static_cast<std::size_t>(a)];
    for (std::uint32_t q = 0; q < groups.count; ++q) start[q + 1] += start[q];
    // (for_each_cell visits the fluid's grid first: when it reaches the copies, next[q] is where
    // group q's fluid ends)
    std::vector<std::size_t> next(start.begin(), start.end() - 1), fluid_end;
    for_each_cell([&](const std::array<int, 3>& k, std::uint32_t b, std::uint32_t e) {
        if (b >= n_fluid_ && fluid_end.empty()) fluid_end = next;
        std::size_t& at = next[groups.of_slab[static_cast<std::size_t>(k[axis])]];
        for (std::uint32_t i = b; i < e; ++i) active_[at++] = i;
    });
    if (fluid_end.empty()) fluid_end = next;
    // The pair loops visit each group's fluid only: a boundary copy never scans (see
    // for_each_pair_range()), its pairs are its fluid partners'.
    for (auto& c : group_colours_) c.clear();
    for (std::uint32_t q = 0; q < groups.count; ++q)
        if (start[q] < fluid_end[q]) group_colours_[static_cast<std::size_t>(groups.colour(q))].emplace_back(start[q], fluid_end[q]);
}

// The passes themselves (pass_strain_and_continuity(), update_stress(), pass_momentum(),
// pass_basal_friction()): solver_passes.cpp.
template <class Between>
void Solver::evaluate_passes(const Between& between) {
    if (kernel_.type == KernelType::WendlandC2) {
        const simd::WendlandC2Gradient g(kernel_.h);
        pass_strain_and_continuity(g);
        between();
        pass_momentum(g);
    } else {
        const simd::CubicSplineGradient g(kernel_.h);
        pass_strain_and_continuity(g);
        between();
        pass_momentum(g);
    }
    if (cfg_.basal.enabled()) pass_basal_friction();
}

void Solver::update_volumes() {
    parallel_for(ps_.size(), [&](std::size_t i) { vol_[i] = ps_.mass[i] / ps_.rho[i]; });
}

// mDBC (boundary_mdbc.hpp): each boundary copy with a ghost node takes the fluid's density
// there, carried back to it along the interpolated gradient, floored at rho0 (no suction, §8.2).
void Solver::mdbc_boundary_density() {
    const std::size_t nf = n_fluid_, nw = ps_.size() - nf;
    const Real *x = ps_.x.data(), *y = ps_.y.data(), *z = ps_.z.data();
    const tait::Params eos{cfg_.rho0, cfg_.sound_speed};
    parallel_blocks(nw, 256, [&](std::size_t k0, std::size_t k1) {
        NeighbourSearch::RowCache cache;
        for (std::size_t k = k0; k < k1; ++k) {
            const std::size_t i = nf + k;
            const std::uint32_t o = origin_[i];
            if (!static_.has_ghost(o)) continue;
            const double ox = static_.ghost_x[o], oy = static_.ghost_y[o], oz = static_.ghost_z[o];
            mdbc::GhostMoments m;
            search_.for_each_point_neighbour(
                x[i] + ox, y[i] + oy, z[i] + oz, x, y, z,
                [&](std::uint32_t j, Real dx, Real dy, Real dz, Real r2) {
                    const double r = std::sqrt(double(r2));
                    m.add(vol_[j], ps_.mass[j], dx, dy, dz, kernel_.w(r), kernel_.grad_factor(r));
                },
                &cache);
            const Real rho = dynamic_boundary::density_floor(
                static_cast<Real>(mdbc::boundary_density(m, ox, oy, oz, cfg_.rho0)), static_cast<Real>(cfg_.rho0));
            ps_.rho[i] = rho;
            ps_.p[i] = static_cast<Real>(tait::pressure(rho, eos));
            vol_[i] = ps_.mass[i] / rho;
        }
    });
}

void Solver::evaluate() {
    update_volumes();
    if (mdbc_) mdbc_boundary_density();
    mirror_walls();
    evaluate_passes([&] { update_stress(); });
}

// Mirrored walls: the ghosts' weights for the positions of this evaluation and the copies'
// viscous velocities from the fluid's (pass 1; the implicit solve mirrors its own iterates).
void Solver::mirror_walls() {
    if (!mirrored_walls()) return;
    mirror_weights();
    const Real* v[3] = {ps_.vx.data(), ps_.vy.data(), ps_.vz.data()};
    Real* u[3] = {wall_u_[0].data(), wall_u_[1].data(), wall_u_[2].data()};
    parallel_for(n_fluid_, [&](std::size_t i) { u[0][i] = u[1][i] = u[2][i] = 0; });  // pass 1 subtracts every row
    mirror_velocity(v, u);
}

BoundarySelection Solver::boundary_selection() const {
    BoundarySelection b;
    b.drift = selection_drift_;
    b.wall_grid_drift = wall_search_.drift();
    if (selection_drift_ < skin(cfg_))
        for (std::uint32_t k : selected_) b.ids.push_back(static_.id[k]);
    return b;
}

void Solver::set_boundary_selection(const BoundarySelection& b) {
    selection_drift_ = b.drift;
    if (selection_drift_ >= skin(cfg_)) return;  // the next step selects anew
    selected_ = static_.indices_of(b.ids);
    wall_grid_built_ = false;
    restored_wall_drift_ = b.wall_grid_drift;
}

Rates Solver::evaluate_rates() {
    sort_and_bin();
    evaluate();
    Rates r;
    r.drho = drho_;
    r.ax = ax_;
    r.ay = ay_;
    r.az = az_;
    for (int a = 0; a < 9; ++a) {
        r.L[a] = l_[a];
        for (Real& v : r.L[a]) v *= 2;  // the arrays hold L/2 after the strain-rate pass
    }
    r.mu_eff = mu_;
    r.active.assign(ps_.size(), 0);
    for (std::uint32_t i : active_) r.active[i] = 1;
    return r;
}

// The limits of (33), per particle: the force limit cfl sqrt(h/|a|), the acoustic limit
// cfl h / (c + |u|) and the viscous limit viscous_number h^2 / nu of a fluid particle. The
// acoustic limit's signal speed is Cs + |u| (33); the leapfrog's stability ends abruptly at
// omega dt = 2 (docs/model.md §9.5), so it takes the local sound speed of the Tait law (11a) of
// every active particle, fluid and boundary, c_i + |u_i| (33a): 3.4 Cs at rho = 1.5 rho0, where a
// debris front rams a dam at high Mach. (The predictor-corrector keeps (33): its stored
// regression figures are the one-dam run's with it.) Every limit is monotone in the quantity it
// bounds, so the least over the particles equals the limit of the largest |a|, |u|, nu.
// A wall particle's limit is weighed by its contact with the fluid, w (33b, wall_contact()): its
// density is stiff only towards the fluid it touches. Where its unweighted limit is at least
// `bound` it cannot be the least, and is returned unweighted (next_dt() passes the fluid's least).
Solver::StepLimit Solver::step_limit(std::size_t i, double bound) const {
    const double h = kernel_.h;
    const auto& num = cfg_.numerics;
    const bool fluid = ps_.kind[i] == Kind::Fluid, leapfrog = num.integrator == Integrator::Leapfrog;
    StepLimit out{std::numeric_limits<double>::infinity(), "dt_max"};
    auto consider = [&](double dt, const char* name) {
        if (dt < out.dt) out = {dt, name};
    };
    if (!fluid && !leapfrog) return out;
    const double u = fluid ? std::sqrt(double(ps_.vx[i]) * ps_.vx[i] + double(ps_.vy[i]) * ps_.vy[i] +
                                       double(ps_.vz[i]) * ps_.vz[i])
                           : 0.0;
    const double c = leapfrog ? tait::local_sound_speed(std::max(double(ps_.rho[i]), cfg_.rho0),
                                                        tait::Params{cfg_.rho0, cfg_.sound_speed})
                              : cfg_.sound_speed;
    if (!fluid) {  // (33b): a wall particle's sound speed weighed by its contact with the fluid
        const double dt = num.cfl * h / c;
        if (dt >= bound) return {dt, "the acoustic limit cfl h / (c + |u|)"};  // not the least: no need to weigh
        consider(num.cfl * h / (c * wall_contact(i)), "the acoustic limit cfl h / (w c) of a wall particle");
        return out;
    }
    consider(num.cfl * h / (c + u), "the acoustic limit cfl h / (c + |u|)");
    const double a2 = double(ax_[i]) * ax_[i] + double(ay_[i]) * ay_[i] + double(az_[i]) * az_[i];
    if (a2 > 0.0) consider(num.cfl * std::sqrt(h / std::sqrt(a2)), "the force limit cfl sqrt(h / |a|)");
    const double nu = double(mu_dt_[i]) / ps_.rho[i];
    if (nu > 0.0) consider(num.viscous_number * h * h / nu, "the viscous limit viscous_number h^2 / nu");
    return out;
}

// The least limit over the active particles (every fluid particle is active), at most dt_max;
// under the predictor-corrector at most the acoustic limit of fluid at rest, cfl h / Cs.
double Solver::next_dt() const {
    const auto& num = cfg_.numerics;
    double dt = num.dt_max;
    if (num.integrator != Integrator::Leapfrog) dt = std::min(dt, num.cfl * kernel_.h / cfg_.sound_speed);
    const Kind* kind = ps_.kind.data();
    constexpr double none = std::numeric_limits<double>::infinity();
    // the fluid first: a wall particle whose unweighted limit is above the fluid's need not be weighed
    const double fluid_dt = parallel_min(active_.size(), dt, [&](std::size_t k) {
        return kind[active_[k]] == Kind::Fluid ? step_limit(active_[k]).dt : none;
    });
    return parallel_min(active_.size(), fluid_dt, [&](std::size_t k) {
        return kind[active_[k]] == Kind::Fluid ? none : step_limit(active_[k], fluid_dt).dt;
    });
}

// (33b) The contact of wall particle b with the fluid, w = min(1, sqrt(V_b sum_j V_j |grad W_bj|^2 / S)),
// with V_b = m_b / rho0 (in the coupling below, the rho_b of its continuity rate and the 1/rho_b of
// its volume cancel) and S = dp^6 sum |grad W|^2 over the half lattice of spacing dp above a point
// (coupling_ref_): the wall's coupling to the fluid against that of a wall particle under fluid at
// rest on the lattice. The sum is the linearised coupling (a fluid particle's displacement changes the wall's
// density by rho V_j grad W, whose pressure pushes it back by V_b grad W; the squared acoustic
// frequency is the sum over the pairs), so w is the ratio of the two frequencies. A wall in full
// contact keeps its whole local sound speed (11a); one whose fluid has moved to the edge of its
// support, where grad W vanishes, no longer holds the step (docs/model.md §9.5).
double Solver::wall_contact(std::size_t b) const {
    double s = 0.0;
    search_.for_each_point_neighbour(ps_.x[b], ps_.y[b], ps_.z[b], ps_.x.data(), ps_.y.data(), ps_.z.data(),
                                     [&](std::uint32_t j, Real, Real, Real, Real r2) {
                                         const double r = std::sqrt(double(r2));
                                         const double g = kernel_.grad_factor(r) * r;
                                         s += double(vol_[j]) * g * g;
                                     });
    return std::min(1.0, std::sqrt(double(ps_.mass[b]) / cfg_.rho0 * s / coupling_ref_));
}

void Solver::restore_start_of_step() {
    ps_.x = x0_; ps_.y = y0_; ps_.z = z0_;
    ps_.vx = vx0_; ps_.vy = vy0_; ps_.vz = vz0_;
    ps_.rho = rho0_;
    update_pressure();
}

// Why fluid particle i is in an invalid state, or nullptr.
const char* Solver::invalid_state(std::size_t i) const {
    if (ps_.kind[i] != Kind::Fluid) return nullptr;
    const Real v[7] = {ps_.x[i], ps_.y[i], ps_.z[i], ps_.vx[i], ps_.vy[i], ps_.vz[i], ps_.rho[i]};
    for (Real c : v)
        if (!std::isfinite(c)) return "non-finite value (NaN or Inf)";
    static const char* left[3] = {"left the domain along x", "left the domain along y", "left the domain along z"};
    const Domain& dom = cfg_.domain;
    if (dom.outflow) return nullptr;  // removed at the next step instead
    for (int a = 0; a < 3; ++a)
        if (!dom.periodic[a] && (v[a] < dom.lo[a] || v[a] > dom.hi[a])) return left[a];
    return nullptr;
}

void Solver::check_state() {
    // Parallel scan for any failure; then the first offender in storage order (deterministic).
    const double bad = parallel_max(ps_.size(), -1.0, [&](std::size_t i) { return invalid_state(i) ? 1.0 : -1.0; });
    if (bad < 0.0) return;
    std::size_t i = 0;
    while (!invalid_state(i)) ++i;
    std::ostringstream msg;
    msg << "unstable run at step " << steps_ + 1 << ", t = " << time_ + dt_ << " s: " << invalid_state(i) << ": "
        << describe_particle(ps_, i);
    const std::uint32_t id = ps_.id[i];
    restore_start_of_step();
    throw SimulationError(msg.str(), steps_ + 1, time_ + dt_, id);
}

void Solver::step() {
    // Fluid at rest carries velocities and accelerations near zero: denormals would slow every
    // operation on them ~100x. Every thread flushes them, whoever created it and whatever a
    // library did to its control word since.
    flush_denormals_on_every_thread();
    if (cfg_.numerics.integrator == Integrator::Leapfrog) step_leapfrog();
    else step_symplectic();
}

// docs/model.md §9 (30)-(32): forces at t^n give the step and the predictor to t^{n+1/2},
// forces there the corrector.
// The state at the start of the step, restored if the step fails (restore_start_of_step()).
void Solver::save_start_of_step() {
    parallel_for(ps_.size(), [&](std::size_t i) {
        x0_[i] = ps_.x[i]; y0_[i] = ps_.y[i]; z0_[i] = ps_.z[i];
        vx0_[i] = ps_.vx[i]; vy0_[i] = ps_.vy[i]; vz0_[i] = ps_.vz[i];
        rho0_[i] = ps_.rho[i];
    });
}

// dt_ from the forces just evaluated (next_dt()); a run whose step falls below dt_min is unstable.
void Solver::new_time_step() {
    dt_ = next_dt();
    if (!(dt_ >= cfg_.numerics.dt_min)) {
        std::ostringstream msg;
        // the particle that sets the step (the first in storage order with the least limit); a
        // wall is weighed (33b) only where it could undercut the least so far
        std::size_t i = active_.empty() ? 0 : active_.front();
        StepLimit limit{std::numeric_limits<double>::infinity(), "dt_max"};
        for (std::uint32_t k : active_)
            if (const StepLimit l = step_limit(k, limit.dt); l.dt < limit.dt) {
                limit = l;
                i = k;
            }
        msg << "unstable run at step " << steps_ + 1 << ", t = " << time_ << " s: time step " << dt_
            << " s fell below dt_min = " << cfg_.numerics.dt_min << " s; the smallest limit is " << limit.name << ", "
            << limit.dt << " s, set by " << describe_particle(ps_, i);
        throw SimulationError(msg.str(), steps_ + 1, time_, ps_.id[i]);
    }
}

// An inlet's piston lets go when it rams slower fluid ahead: when what pushes it back
// decelerates it by more than g along the stream (it then keeps its acceleration, and its
// velocity no longer being the stream's, it stays free)
void Solver::release_pistons() {
    for (const InletHold& h : holds_) {
        const double g = std::sqrt(cfg_.gravity[0] * cfg_.gravity[0] + cfg_.gravity[1] * cfg_.gravity[1] + cfg_.gravity[2] * cfg_.gravity[2]);
        parallel_for(held_.size(), [&](std::size_t i) {
            if (held_[i] && ps_.id[i] >= h.id_begin && ps_.id[i] < h.id_end &&
                h.normal[0] * ax_[i] + h.normal[1] * ay_[i] + h.normal[2] * az_[i] < -g)
                held_[i] = 0;
        });
    }
}

// A fluid particle's velocity from the start of the step over `span`; an inlet's piston (held)
// keeps its velocity.
inline void Solver::kick(std::size_t i, Real span) {
    const bool held = i < held_.size() && held_[i];
    ps_.vx[i] = held ? vx0_[i] : vx0_[i] + span * ax_[i];
    ps_.vy[i] = held ? vy0_[i] : vy0_[i] + span * ay_[i];
    ps_.vz[i] = held ? vz0_[i] : vz0_[i] + span * az_[i];
}

void Solver::step_symplectic() {
    sort_and_bin();
    save_start_of_step();

    // Forces at t^n give the step size and the predictor.
    evaluate();
    new_time_step();
    release_pistons();
    const Real hdt = static_cast<Real>(0.5 * dt_);
    const Real rho_floor = static_cast<Real>(cfg_.rho0);
    const Kind* kind = ps_.kind.data();
    parallel_for(active_.size(), [&](std::size_t k) {
        const std::size_t i = active_[k];
        if (kind[i] == Kind::Fluid) {
            ps_.rho[i] = rho0_[i] + hdt * drho_[i];
            kick(i, hdt);
        } else if (integrates_density(i)) {
            ps_.rho[i] = dynamic_boundary::density_floor(rho0_[i] + hdt * drho_[i], rho_floor);
        }
    });
    if (implicit_viscosity()) solve_viscous(hdt, false);  // at x^n, where the pairs were found
    parallel_for(n_fluid_, [&](std::size_t i) {
        ps_.x[i] = x0_[i] + hdt * vx0_[i];
        ps_.y[i] = y0_[i] + hdt * vy0_[i];
        ps_.z[i] = z0_[i] + hdt * vz0_[i];
    });
    update_pressure();
    // fluid moved by hdt * v0 since the cells were built
    const double drift = 0.5 * dt_ * parallel_max(n_fluid_, 0.0, [&](std::size_t i) {
        return std::sqrt(double(vx0_[i]) * vx0_[i] + double(vy0_[i]) * vy0_[i] + double(vz0_[i]) * vz0_[i]);
    });
    search_.set_drift(drift);
    wall_search_.set_drift(drift);

    // Forces at t^{n+1/2} for the corrector.
    evaluate();
    const Real fdt = static_cast<Real>(dt_);
    parallel_for(active_.size(), [&](std::size_t k) {
        const std::size_t i = active_[k];
        if (kind[i] == Kind::Fluid) {
            ps_.rho[i] = pade_density(rho0_[i], drho_[i], ps_.rho[i], fdt);
            kick(i, fdt);
        } else if (integrates_density(i)) {
            ps_.rho[i] = dynamic_boundary::density_floor(pade_density(rho0_[i], drho_[i], ps_.rho[i], fdt), rho_floor);
        }
    });
    if (implicit_viscosity()) solve_viscous(fdt, true);  // at x^{n+1/2}, where the corrector's forces were evaluated
    parallel_for(n_fluid_, [&](std::size_t i) {
        ps_.x[i] = x0_[i] + hdt * (ps_.vx[i] + vx0_[i]);
        ps_.y[i] = y0_[i] + hdt * (ps_.vy[i] + vy0_[i]);
        ps_.z[i] = z0_[i] + hdt * (ps_.vz[i] + vz0_[i]);
    });
    finish_step(2.0 * drift / std::max(dt_, 1e-300));
}

// docs/model.md §9.5 (31a)-(31c): the staggered leapfrog, one force evaluation per step. At the start
// of step n the particles hold x^n, v^{n-1/2} and rho^{n-1}; dt_ is the last step's,
// t^{n-1} -> t^n. Binned at x^n, pass 1 gives the density rates with v^{n-1/2} (the velocity
// of that interval), which take rho^{n-1} to rho^n (the symplectic corrector's form); the
// pressure, the stress and pass 2 then give a^n, the new step dt^n, the kick
// v^{n+1/2} = v^{n-1/2} + (dt^{n-1} + dt^n)/2 a^n (a half kick at the first step) and the drift
// x^{n+1} = x^n + dt^n v^{n+1/2}. The forces are evaluated where the particles were binned: no
// drift in the cells.
void Solver::step_leapfrog() {
    sort_and_bin();  // the fluid's grid built anew, its drift 0; the copies' grid may keep the last step's
    wall_search_.set_drift(0);
    save_start_of_step();
    const double last = dt_;  // t^{n-1} -> t^n (0 at the first step)
    const Real rho_floor = static_cast<Real>(cfg_.rho0);
    const Kind* kind = ps_.kind.data();
    update_volumes();
    mirror_walls();
    evaluate_passes([&] {
        parallel_for(active_.size(), [&](std::size_t k) {
            const std::size_t i = active_[k];
            if (kind[i] == Kind::Fluid) ps_.rho[i] = pade_density(rho0_[i], drho_[i], ps_.rho[i], static_cast<Real>(last));
            else if (integrates_density(i))
                ps_.rho[i] = dynamic_boundary::density_floor(pade_density(rho0_[i], drho_[i], ps_.rho[i], static_cast<Real>(last)), rho_floor);
            vol_[i] = ps_.mass[i] / ps_.rho[i];
        });
        if (mdbc_) mdbc_boundary_density();  // from the fluid's rho^n
        update_pressure();
        update_stress();
    });
    new_time_step();
    release_pistons();
    const Real span = static_cast<Real>(0.5 * (last + dt_)), fdt = static_cast<Real>(dt_);
    parallel_for(n_fluid_, [&](std::size_t i) { kick(i, span); });
    if (implicit_viscosity()) solve_viscous(span, true);  // at x^n, where the forces were evaluated
    parallel_for(n_fluid_, [&](std::size_t i) {
        ps_.x[i] = x0_[i] + fdt * ps_.vx[i];
        ps_.y[i] = y0_[i] + fdt * ps_.vy[i];
        ps_.z[i] = z0_[i] + fdt * ps_.vz[i];
    });
    finish_step(0.0);
}

// The end of a step, after the fluid moved: the periodic wrap, the state check, the pressure,
// the forces on the bodies, the boundary's densities back to the store, the selection's drift
// (v_start: the largest fluid speed the positions advanced with besides the end velocities),
// the compressibility figures and the clock.
void Solver::finish_step(double v_start) {
    const std::size_t n = ps_.size();
    const Kind* kind = ps_.kind.data();
    // Periodic wrap.
    const Domain& dom = cfg_.domain;
    Real* pos[3] = {ps_.x.data(), ps_.y.data(), ps_.z.data()};
    for (int a = 0; a < 3; ++a) {
        if (!dom.periodic[a]) continue;
        const Real lo = static_cast<Real>(dom.lo[a]), len = static_cast<Real>(dom.length(a));
        parallel_for(n, [&](std::size_t i) {
            Real v = pos[a][i];
            if (v < lo) v += len;
            else if (v >= lo + len) v -= len;
            pos[a][i] = v;
        });
    }
    check_state();
    update_pressure();

    for (auto& f : body_force_) f = {0.0, 0.0, 0.0};
    for (std::uint32_t i : active_) {
        if (kind[i] != Kind::Boundary) continue;
        auto& f = body_force_[ps_.body[i]];
        f[0] += double(ps_.mass[i]) * ax_[i];
        f[1] += double(ps_.mass[i]) * ay_[i];
        f[2] += double(ps_.mass[i]) * az_[i];
    }
    if (cfg_.basal.enabled())  // the basal traction's reaction (of the corrector's evaluation)
        for (std::size_t i = 0; i < n_fluid_; ++i) {
            auto& f = body_force_[basal_body_[i]];
            for (int a = 0; a < 3; ++a) f[static_cast<std::size_t>(a)] += basal_force_[static_cast<std::size_t>(a)][i];
        }
    write_back_boundary();
    // how far the fluid may have moved since the boundary selection: x1 - x0 = dt (v0 + v1)/2
    const double v1 = parallel_max(n_fluid_, 0.0, [&](std::size_t i) {
        return std::sqrt(double(ps_.vx[i]) * ps_.vx[i] + double(ps_.vy[i]) * ps_.vy[i] + double(ps_.vz[i]) * ps_.vz[i]);
    });
    selection_drift_ += dt_ * std::max(v1, v_start);
    // compressibility: the largest Mach number and density deviation of the fluid
    mach_ = v1 / cfg_.sound_speed;
    const double rho0 = cfg_.rho0;
    density_deviation_ = parallel_max(n_fluid_, 0.0, [&](std::size_t i) { return std::abs(ps_.rho[i] / rho0 - 1.0); });
    time_ += dt_;
    ++steps_;
    if (cfg_.numerics.max_mach > 0 && mach_ > cfg_.numerics.max_mach) check_bulk_mach(v1);
}

// The flow, not a splash, faster than max_mach Cs: at least 1% of the fluid (the 99th percentile
// of the speeds, as the density's in density_deviation_detail()). A lone particle flung out of an
// impact may pass Cs and leave the flow weakly compressible; a flow of which 1% does is not.
// Only when the fastest particle is over the limit (so not every step); the state is valid and
// the run keeps it.
void Solver::check_bulk_mach(double v_max) {
    deviation_work_.resize(n_fluid_);
    std::size_t fastest = 0;
    for (std::size_t i = 0; i < n_fluid_; ++i) {
        deviation_work_[i] = std::sqrt(double(ps_.vx[i]) * ps_.vx[i] + double(ps_.vy[i]) * ps_.vy[i] + double(ps_.vz[i]) * ps_.vz[i]);
        if (deviation_work_[i] >= v_max && deviation_work_[fastest] < v_max) fastest = i;
    }
    const std::size_t k = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n_fluid_))) - 1;
    std::nth_element(deviation_work_.begin(), deviation_work_.begin() + static_cast<std::ptrdiff_t>(k), deviation_work_.end());
    const double bulk = deviation_work_[k] / cfg_.sound_speed;
    if (bulk <= cfg_.numerics.max_mach) return;
    std::ostringstream msg;
    msg << "supersonic run at step " << steps_ << ", t = " << time_ << " s: the debris reached Mach " << bulk
        << " (1% of it at |u| >= " << deviation_work_[k] << " m/s against Cs = " << cfg_.sound_speed
        << " m/s), above numerics.max_mach = " << cfg_.numerics.max_mach
        << "; beyond it the flow outruns its own pressure waves and weakly compressible SPH does not hold (it assumes "
           "Mach <= 0.1): raise the sound speed ([sound] u_max above the flow's speed, Cs = 10 u_max). Fastest: "
        << describe_particle(ps_, fastest);
    throw SimulationError(msg.str(), steps_, time_, ps_.id[fastest]);
}

DensityDeviation Solver::density_deviation_detail() {
    DensityDeviation d;
    if (n_fluid_ == 0) return d;
    const double rho0 = cfg_.rho0;
    deviation_work_.resize(n_fluid_);
    std::size_t worst = 0;
    for (std::size_t i = 0; i < n_fluid_; ++i) {
        deviation_work_[i] = std::abs(ps_.rho[i] / rho0 - 1.0);
        if (deviation_work_[i] > deviation_work_[worst]) worst = i;
    }
    d.largest = deviation_work_[worst];
    d.at_largest = ps_.rho[worst] / rho0 - 1.0;
    d.where = {ps_.x[worst], ps_.y[worst], ps_.z[worst]};
    // the smallest value that at least 99% of the particles do not exceed
    const std::size_t k = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n_fluid_))) - 1;
    std::nth_element(deviation_work_.begin(), deviation_work_.begin() + static_cast<std::ptrdiff_t>(k), deviation_work_.end());
    d.p99 = deviation_work_[k];
    return d;
}

Diagnostics Solver::diagnostics() const {
    Diagnostics d;
    for (std::size_t i = 0; i < n_fluid_; ++i) {  // the fluid is [0, n_fluid_)
        const double m = ps_.mass[i];
        const double u2 = double(ps_.vx[i]) * ps_.vx[i] + double(ps_.vy[i]) * ps_.vy[i] + double(ps_.vz[i]) * ps_.vz[i];
        d.fluid_mass += m;
        d.kinetic_energy += 0.5 * m * u2;
        d.momentum[0] += m * ps_.vx[i];
        d.momentum[1] += m * ps_.vy[i];
        d.momentum[2] += m * ps_.vz[i];
        d.max_speed = std::max(d.max_speed, std::sqrt(u2));
    }
    return d;
}

double Solver::bytes_per_particle() const {
    // Everything held, counted from the arrays themselves, per particle of the run (fluid and
    // boundary; the step's copies of boundary particles are not counted twice).
    std::size_t bytes = ps_.bytes();
    auto add = [&](const auto& v) { bytes += v.capacity() * sizeof(v[0]); };
    for (const RealArray* v : work_arrays(*this)) add(*v);
    ViscousWork::for_each(vw_, add);
    add(active_);
    add(origin_);
    add(keep_);
    add(selected_);
    add(wall_order_);
    bytes += permute_scratch_.bytes();
    bytes += search_.bytes() + wall_search_.bytes();
    for (const RealArray& a : wall_scratch_) add(a);
    for (const RealArray& a : wall_u_) add(a);  // mirrored walls (empty otherwise)
    add(mirror_.start);
    add(mirror_.index);
    add(mirror_.weight);
    const double static_bytes = static_.bytes_per_particle() * double(static_.size());
    return (double(bytes) + static_bytes) / double(std::max<std::size_t>(1, n_fluid_ + static_.size()));
}

}  // namespace debrisflow
