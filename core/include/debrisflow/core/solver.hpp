#pragma once
// Weakly compressible SPH solver (docs/model.md §3-§9):
//   continuity with density diffusion, momentum with the symmetric pressure term and the
//   shear-stress divergence (tau_i + tau_j)/(rho_i rho_j), gravity, Tait EoS, dynamic boundary
//   particles (Crespo, Gomez-Gesteira & Dalrymple 2007, CMC 5:173), symplectic position-Verlet
//   predictor-corrector (Leimkuhler & Matthews 2015; as in DualSPHysics, Dominguez et al. 2022,
//   Comp. Part. Mech. 9:867, eqs. 21-23) with a variable time step, or a staggered leapfrog
//   with one force evaluation per step (Störmer-Verlet; Hairer, Lubich & Wanner 2003, Acta
//   Numerica 12:399; docs/model.md §9.5).
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/core/basal_friction_rheology.hpp"
#include "debrisflow/core/basal_friction_voellmy.hpp"
#include "debrisflow/core/density_diffusion.hpp"
#include "debrisflow/core/domain.hpp"
#include "debrisflow/core/kernel.hpp"
#include "debrisflow/core/named_choice.hpp"
#include "debrisflow/core/neighbour_search.hpp"
#include "debrisflow/core/particles.hpp"
#include "debrisflow/core/rheology.hpp"
#include "debrisflow/core/static_boundary.hpp"

namespace debrisflow {

enum class ViscousLimit { RateDependent, Apparent };
/// "rate_dependent" (default), "apparent": which viscosity the viscous time-step limit uses.
const ChoiceRegistry<ViscousLimit>& viscous_limits();

/// How the shear stress tau = 2 mu_eff D' is integrated (docs/model.md §9.6): "explicit"
/// (default; in the momentum pass with the pressure) or "implicit" (backward Euler in the
/// velocities with mu_eff frozen at the stage's evaluation: per stage a symmetric positive
/// definite system, solved by preconditioned conjugate gradients, or BiCGSTAB under mirrored
/// walls; Weiler et al. 2018).
enum class ViscousIntegration { Explicit, Implicit };
const ChoiceRegistry<ViscousIntegration>& viscous_integrations();

/// The time integration (docs/model.md §9, §9.5): "symplectic" (default; two force evaluations a
/// step) or "leapfrog" (staggered, one force evaluation a step).
enum class Integrator { Symplectic, Leapfrog };
const ChoiceRegistry<Integrator>& integrators();

/// How the boundary particles get their density (docs/model.md §8.1, §8.1a): "dbc" (default;
/// integrated by continuity, Crespo et al. 2007) or "mdbc" (the fluid's density at a ghost node
/// mirrored across the boundary surface, English et al. 2021; boundary_mdbc.hpp).
enum class BoundaryModel { Dbc, Mdbc };
const ChoiceRegistry<BoundaryModel>& boundary_models();

/// The velocity the boundary particles take in the viscous terms (docs/model.md §8.1b):
/// "at_rest" (default; zero, the no-slip plane through the outer boundary layer's centres) or
/// "mirrored" (the mirror image -u_g of the fluid's velocity at the particle's ghost node,
/// interpolated with first-order consistency: the no-slip plane on the boundary surface, half a
/// spacing outside; Adami, Hu & Adams 2012, J. Comput. Phys. 231:7057, eq. 22-23, with the
/// ghost nodes of English et al. 2021). "mirrored" needs viscous_integration = "implicit".
enum class WallVelocity { AtRest, Mirrored };
const ChoiceRegistry<WallVelocity>& wall_velocities();

struct NumericalOptions {
    KernelType kernel = KernelType::WendlandC2;
    double coef_h = 1.73;  // h = coef_h * dp
    DensityDiffusion diffusion = DensityDiffusion::Fourtakas;
    double delta = 0.1;                  // density-diffusion coefficient
    double artificial_viscosity = 0.0;   // Monaghan alpha (0: physical viscosity only)
    double artificial_stress = 0.0;      // Monaghan (2000) epsilon against clumping in tension (0: off)
    double cfl = 0.2;                    // force and acoustic limits
    double viscous_number = 0.125;       // dt_v = viscous_number h^2 rho / mu (Morris et al. 1997)
    /// mu in dt_v: the rate-dependent part of mu_eff (default) or the whole apparent viscosity.
    ViscousLimit viscous_limit = ViscousLimit::RateDependent;
    Integrator integrator = Integrator::Symplectic;
    ViscousIntegration viscous_integration = ViscousIntegration::Explicit;
    double viscous_tolerance = 1.0e-4;  // implicit: ||r||_M <= tol ||b||_M ends the iterations
    int viscous_max_iterations = 200;   // implicit: at most this many per solve
    BoundaryModel boundary = BoundaryModel::Dbc;
    WallVelocity wall_velocity = WallVelocity::AtRest;  // in the viscous terms
    bool viscous_stabilisation = true;   // pairwise odd-even correction of the tensor viscous term
    double dt_min = 1.0e-8;              // below this the run is declared unstable [s]
    double max_mach = 1.0;               // 1% of the fluid faster than max_mach Cs stops the run as unstable (0: no limit)
    double dt_max = 1.0e-2;              // [s]
    double mu_max = std::numeric_limits<double>::infinity();  // cap on mu_eff [Pa s]
};

/// Basal friction on chosen boundary bodies (docs/model.md "Basal friction"): those bodies are
/// free-slip for the bulk rheology (their pairs with the fluid keep only the pressure term) and
/// the fluid next to them gets a bed traction instead: Voellmy's (basal_friction_voellmy.hpp) or
/// the bulk law's own at the bed's slip rate (basal_friction_rheology.hpp). No body: the bulk
/// rheology meets every wall (no-slip).
struct BasalFriction {
    enum class Law { Voellmy, Rheology };
    Law law = Law::Voellmy;
    voellmy::Params voellmy;
    std::vector<int> bodies;  // body ids
    bool enabled() const { return !bodies.empty(); }
};

struct SolverConfig {
    Domain domain;
    std::array<double, 3> gravity{0.0, 0.0, -9.81};
    double dp = 0.01;            // particle spacing [m]
    double rho0 = 1000.0;        // reference density [kg/m3]
    double sound_speed = 10.0;   // Cs [m/s]
    RheologyParams rheology;
    NumericalOptions numerics;
    BasalFriction basal;
    double h() const { return numerics.coef_h * dp; }
};

/// A run that went unstable. The solver has restored the last good state before throwing.
class SimulationError : public std::runtime_error {
public:
    SimulationError(const std::string& what, std::size_t step, double time, std::uint32_t particle)
        : std::runtime_error(what), step(step), time(time), particle(particle) {}
    std::size_t step;
    double time;
    std::uint32_t particle;  // particle id, or UINT32_MAX if none
};

/// The rates of one force evaluation at the current state (Solver::evaluate_rates()), per
/// particle in the solver's current order: what the integrator would use.
struct Rates {
    RealArray drho;                  // density rate [kg/m3/s]
    RealArray ax, ay, az;            // acceleration (fluid: with gravity; boundary: fluid force / mass) [m/s2]
    std::array<RealArray, 9> L;      // velocity gradient L_ab = du_a/dx_b, row-major [1/s]
    RealArray mu_eff;                // apparent viscosity [Pa s]
    std::vector<std::uint8_t> active;  // 1 where evaluated (fluid, and boundary particles near fluid)
};

/// Which boundary particles the solver works on next to the fluid (their ids) and how far the
/// fluid may have moved since they were selected: saved with a checkpoint, so a resumed run works
/// on the same particles in the same order (bit-identical).
struct BoundarySelection {
    std::vector<std::uint32_t> ids;
    double drift = std::numeric_limits<double>::infinity();  // >= the skin: select anew
    // what the copies' grid was last widened by (set_drift: the symplectic corrector's drift):
    // the grid is kept between selections, so the first evaluation of the next step scans that
    // window, and a resume must scan the same one (the candidates' lanes, hence the sums)
    double wall_grid_drift = 0;
};

/// The implicit viscous solves so far (numerics.viscous_integration = "implicit").
struct ViscousSolveStats {
    std::uint64_t solves = 0, iterations = 0;
    std::uint64_t unconverged = 0;  // solves that stopped at viscous_max_iterations
    int last_iterations = 0;
    double last_residual = 0.0;  // ||r||_M / ||b||_M at the end of the last solve
};

/// The fluid's density deviation rho/rho0 - 1 after a step, in detail (Solver::density_deviation_detail()).
/// The largest alone can be one particle: the 99th percentile says what the bulk of the debris does.
struct DensityDeviation {
    double largest = 0.0;      // the largest |rho/rho0 - 1| over the fluid (density_deviation(), and fluid added since)
    double at_largest = 0.0;   // rho/rho0 - 1 of that particle: > 0 compressed, < 0 expanded (in tension)
    std::array<double, 3> where{0.0, 0.0, 0.0};  // that particle's position [m, the solver's frame]
    double p99 = 0.0;          // the 99th percentile of |rho/rho0 - 1|: all but 1% of the fluid lie within it
};

struct Diagnostics {
    double fluid_mass = 0.0;
    double kinetic_energy = 0.0;
    std::array<double, 3> momentum{0.0, 0.0, 0.0};
    double max_speed = 0.0;
};

class Solver {
public:
    /// body_count: number of boundary bodies (body ids must be < body_count).
    Solver(const SolverConfig& config, ParticleSet particles, int body_count);

    /// Advances one full time step.
    void step();

    double time() const { return time_; }
    double dt() const { return dt_; }
    std::size_t step_count() const { return steps_; }
    const SolverConfig& config() const { return cfg_; }
    /// The particles of the current step: the fluid and copies of the boundary particles within
    /// reach of it (the whole boundary: boundary()).
    const ParticleSet& particles() const { return ps_; }
    /// Every boundary particle (walls, terrain, structures), in a store of its own.
    const StaticBoundary& boundary() const { return static_; }
    StaticBoundary& boundary() { return static_; }
    /// Per particle (current order): apparent viscosity and strain-rate magnitude of the last evaluation.
    const RealArray& mu_eff() const { return mu_; }
    const RealArray& strain_rate() const { return gd_; }
    /// Force of the fluid on each body (pressure, shear, artificial viscosity and the odd-even
    /// term: every pair term of the momentum pass), from the last step's corrector [N].
    const std::vector<std::array<double, 3>>& body_forces() const { return body_force_; }
    Diagnostics diagnostics() const;
    /// After the last step: the largest |u| / Cs and the largest |rho / rho0 - 1| of the fluid.
    /// Weakly compressible SPH assumes Mach <= 0.1 (density errors go as Mach^2).
    double mach() const { return mach_; }
    double density_deviation() const { return density_deviation_; }
    /// After the last step: the largest deviation's sign and place, and the 99th percentile
    /// (O(fluid): one scan and a selection on a work array that keeps its capacity).
    DensityDeviation density_deviation_detail();
    const ViscousSolveStats& viscous_solves() const { return viscous_stats_; }
    std::size_t fluid_count() const { return n_fluid_; }
    std::size_t active_count() const { return active_.size(); }
    /// Pair interactions evaluated since construction (both passes), for the benchmark.
    std::uint64_t interactions() const { return interactions_; }
    /// Bytes held per particle of the run (fluid and boundary) by the step's particle set, the
    /// solver's work arrays, the cell index and the static boundary store (measured from the
    /// arrays' capacities).
    double bytes_per_particle() const;
    /// Bytes held per boundary particle by the static store (fields and its grid).
    double bytes_per_static_particle() const { return static_.bytes_per_particle(); }

    /// Sorts and bins the particles and evaluates the rates at the current state without
    /// advancing (the pass oracle test compares them with a brute-force evaluation).
    Rates evaluate_rates();

    BoundarySelection boundary_selection() const;
    /// Throws std::runtime_error on an id the boundary does not hold.
    void set_boundary_selection(const BoundarySelection& b);

    /// Restores time, step count and the last step's dt (resume from a snapshot; the leapfrog
    /// integrator's first step after it needs that dt).
    void set_clock(double time, std::size_t steps, double last_dt) { time_ = time; steps_ = steps; dt_ = last_dt; }
    /// Adds fluid particles now (a surge that starts, an inflow): after a step, before the next;
    /// they must hold the solver's fields and ids of their own. Their mass counts in injected_mass().
    void add_fluid(const ParticleSet& fluid);
    /// An inlet's buffer: fluid particles with ids in [id_begin, id_end) that still move at the
    /// speed they entered with along n (n . v = speed) keep their velocity (no acceleration: they
    /// move as a piston) while n . x < offset, n a unit vector (the inlet's downstream normal), x
    /// local coordinates, and while they are not compressed (density below 1% above rho0): a
    /// piston that meets slower fluid ahead lets go rather than ram it. Once free, always free.
    struct InletHold {
        std::uint32_t id_begin = 0, id_end = 0;
        std::array<double, 3> normal{1.0, 0.0, 0.0};
        double offset = 0.0, speed = 0.0;
    };
    void set_inlet_holds(std::vector<InletHold> holds) { holds_ = std::move(holds); }
    /// Fluid mass added by add_fluid() so far [kg] (set on resume).
    double injected_mass() const { return injected_mass_; }
    void set_injected_mass(double m) { injected_mass_ = m; }
    /// Fluid mass removed through open boundaries (Domain::outflow) so far [kg].
    double outflow_mass() const { return outflow_mass_; }
    void set_outflow_mass(double m) { outflow_mass_ = m; }

private:
    // Read-only views of the fields the pair loops read.
    struct Fields {
        const Real *x, *y, *z, *vx, *vy, *vz, *rho, *volume;
        const Real* fluid;  // 1 for fluid, 0 for boundary particles (a lane mask in the pair loops)
        const Kind* kind;
    };
    Fields fields() const;
    void sort_and_bin();
    void drop_boundary_copies();
    void remove_outflow();
    void write_back_boundary();
    void resize_work_arrays();
    /// Stops the run (SimulationError) when 1% of the fluid runs faster than numerics.max_mach Cs.
    void check_bulk_mach(double v_max);
    /// The per-particle Real work arrays of self (const or not): one list for resizing and for
    /// bytes_per_particle().
    template <class Self> static auto work_arrays(Self& self);
    void update_pressure();
    /// mDBC: the density, pressure and volume of every boundary copy with a ghost node from the
    /// fluid at its ghost (boundary_mdbc.hpp); the others keep theirs (DBC).
    void mdbc_boundary_density();
    /// Whether boundary copy i integrates its density by continuity (DBC) or takes it from its
    /// ghost node (mDBC).
    bool integrates_density(std::size_t i) const { return !mdbc_ || !static_.has_ghost(origin_[i]); }
    /// vol_ = m / rho of every particle of the step.
    void update_volumes();
    /// Forces at the current state.
    void evaluate();
    /// The two pair passes with `between` run between them (after the pair loop of pass 1):
    /// evaluate() puts the stress there, the leapfrog step the density update first.
    template <class Between> void evaluate_passes(const Between& between);
    /// The stress sigma = tau - p I of every active particle from its velocity gradient and
    /// pressure (the rheology), for the momentum pass.
    void update_stress();
    void step_symplectic();
    void step_leapfrog();
    void save_start_of_step();
    void new_time_step();
    void release_pistons();
    void kick(std::size_t i, Real span);
    void finish_step(double v_start);
    void colour_groups();
    template <class Body> void for_each_group_parallel(const Body& body) const;
    template <class Grad> void pass_strain_and_continuity(const Grad& grad);
    struct PairCaches {  // stencil rows per thread: the fluid's in search_, the copies' in wall_search_
        NeighbourSearch::RowCache fluid, walls;
    };
    template <class Range> void for_each_pair_range(std::size_t i, PairCaches& cache, const Range& range) const;
    template <class Grad> void pass_momentum(const Grad& grad);
    // The implicit viscous solve (viscous_implicit.cpp, docs/model.md §9.6).
    bool implicit_viscosity() const { return cfg_.numerics.viscous_integration == ViscousIntegration::Implicit; }
    /// The fluid's velocities v of the stage (kicked without the shear stress) replaced by the
    /// solution of v' - span a_tau(v') = v, a_tau the shear stress's acceleration with mu_eff of the
    /// stage's evaluation; an inlet's held particles keep theirs. body_forces: the boundary
    /// copies' a_tau at the solution added to their ax_ (the bodies' forces).
    void solve_viscous(Real span, bool body_forces);
    /// out = a_tau(in): the velocity gradient of `in` (boundary rows 0, or under mirrored walls
    /// the mirror of in's fluid rows, written into in), tau = 2 mu_eff D', its divergence, plus the
    /// odd-even term's u_ij part; every active row of out is written.
    void apply_viscous(Real* const in[3], Real* const out[3]);
    /// The iterations of solve_viscous(): conjugate gradients (the symmetric operator of walls at
    /// rest) or BiCGSTAB (mirrored walls make it unsymmetric); the number of iterations made.
    int viscous_cg(Real span, double target, Real* const v[3]);
    int viscous_bicgstab(Real span, double target, Real* const v[3]);
    void viscous_system(Real span, const RealArray* d);  // out = A d = d - span a_tau(d)
    double mass_dot(const RealArray* a, const RealArray* b);
    void add_reaction(Real coef);  // the copies' reaction += coef a_tau of the last application
    // Mirrored walls (numerics.wall_velocity = "mirrored", docs/model.md §8.1b).
    bool mirrored_walls() const { return cfg_.numerics.wall_velocity == WallVelocity::Mirrored; }
    /// The interpolation weights of the fluid at every copy's ghost node, for the stage's positions.
    void mirror_weights();
    /// to's copy rows set to the mirror image -u_g of from's fluid rows at the copies' ghosts.
    void mirror_velocity(const Real* const from[3], Real* const to[3]) const;
    void mirror_walls();  // mirror_weights() and wall_u_ from the fluid's velocities (when on)
    template <class Grad> void viscous_gradient(const Grad& grad, const Real* const in[3]);
    template <class Grad> void viscous_divergence(const Grad& grad, const Real* const in[3], Real* const out[3]);
    template <class Grad> void viscous_diagonal(const Grad& grad, Real span);
    template <class F> void with_gradient(const F& f) const;
    void pass_basal_friction();
    double next_dt() const;
    /// The smallest of the time-step limits (33)/(33a) that active particle i sets [s] and its
    /// name (infinity where none applies): next_dt() takes the least over the particles, the
    /// message of a step below dt_min names the particle and the limit.
    struct StepLimit {
        double dt;
        const char* name;
    };
    StepLimit step_limit(std::size_t i, double bound = std::numeric_limits<double>::infinity()) const;
    double wall_contact(std::size_t b) const;
    double coupling_ref_ = 1.0;  // (33b): S, the half-lattice sum of dp^6 |grad W|^2
    void check_state();
    const char* invalid_state(std::size_t i) const;
    void restore_start_of_step();

    SolverConfig cfg_;
    StaticBoundary static_;  // every boundary particle
    ParticleSet ps_;         // the step's particles: fluid [0, n_fluid_), then boundary copies
    NeighbourSearch search_;       // cells of the fluid
    NeighbourSearch wall_search_;  // cells of the boundary copies (same lattice)
    std::array<RealArray, 2> wall_scratch_;
    std::vector<std::uint32_t> wall_order_;  // the copies' order in wall_search_ (of selected_)
    bool wall_grid_built_ = false;
    double selection_drift_ = std::numeric_limits<double>::infinity();  // see sort_and_bin()
    double restored_wall_drift_ = -1;  // set_boundary_selection(): the grid drift to restore at the next build (< 0: none)
    Kernel kernel_;
    std::size_t n_fluid_ = 0;
    int body_count_ = 0;
    bool mdbc_ = false;  // numerics.boundary == mdbc

    std::vector<std::uint32_t> active_;  // every particle of the step, by group (see solver.cpp)
    static constexpr std::uint32_t kFluidOrigin = UINT32_MAX;
    std::vector<std::uint32_t> origin_;    // per particle: its index in static_ (copies), or kFluidOrigin
    std::vector<std::uint32_t> keep_, selected_;  // reused by sort_and_bin()
    std::array<std::vector<std::uint32_t>, 3> per_slab_;  // reused by colour_groups()
    PermuteScratch permute_scratch_;  // storage reused by the per-step reordering
    // ranges [begin, end) of active_ per group of cell slabs, by colour (see solver.cpp)
    std::array<std::vector<std::pair<std::size_t, std::size_t>>, 3> group_colours_;
    // work arrays (sorted order)
    RealArray x0_, y0_, z0_, vx0_, vy0_, vz0_, rho0_;
    RealArray ax_, ay_, az_, drho_;
    RealArray sxx_, syy_, szz_, sxy_, sxz_, syz_;  // stress tau - p I (momentum pass)
    RealArray l_[9];  // velocity gradient L_ab = du_a/dx_b, row-major (halved after the rheology)
    RealArray mu_, gd_, mu_dt_, vol_, fluid_;
    RealArray slip_;  // 1 for copies of basal-friction bodies (free-slip pairs), else 0
    // the implicit viscous solve's work arrays (sized only when it is on): the operator's input and
    // output, the conjugate gradients' residual, preconditioned residual and direction (3 rows
    // each), the operator's velocity gradient and stress, the Jacobi preconditioner's diagonal
    struct ViscousWork {
        RealArray in[3], out[3], r[3], z[3], d[3];
        RealArray rhat[3], q[3];  // BiCGSTAB's shadow residual and its A p
        RealArray L[9], tau[6], diag;
        RealArray mu_tangent;  // the law's d tau / d gd at the stage's evaluation (the odd-even term's viscosity)
        template <class Self, class F> static void for_each(Self& w, const F& f) {
            for (auto* rows : {w.in, w.out, w.r, w.z, w.d, w.rhat, w.q})
                for (int a = 0; a < 3; ++a) f(rows[a]);
            for (auto& a : w.L) f(a);
            for (auto& a : w.tau) f(a);
            f(w.diag);
            f(w.mu_tangent);
        }
    } vw_;
    std::vector<double> sum_scratch_;
    ViscousSolveStats viscous_stats_;
    // mirrored walls: per copy k (row n_fluid_ + k) the fluid's weights at its ghost node, u_g =
    // sum weight u_j over [start[k], start[k + 1]) (rebuilt at each evaluation), and the copies'
    // viscous velocities (fluid rows 0) that pass 1's velocity gradient uses
    struct MirrorWeights {
        std::vector<std::uint32_t> start, index;
        std::vector<Real> weight;
    } mirror_;
    RealArray wall_u_[3];
    std::vector<std::uint8_t> slip_body_;  // per body id: under basal friction
    // per fluid particle, the last basal-friction evaluation: its force [N] and the body it acts
    // against (the nearest bed particle's), for the bodies' forces
    std::array<RealArray, 3> basal_force_;
    std::vector<std::uint16_t> basal_body_;
    // per fluid particle, what pass_basal_friction()'s first loop finds of the bed next to it
    struct BedContact {
        double grad = 0;             // |G|, the bed indicator's gradient (0: not near the bed)
        double nx = 0, ny = 0, nz = 0;  // the bed normal, out of the bed
        double push = 0;             // N_i, the bed's normal push on the particle [N]
        double distance = 0;         // from the no-slip plane (the bed's centres) [m]
    };
    std::vector<BedContact> basal_near_;
    std::vector<InletHold> holds_;
    std::vector<std::uint8_t> held_;  // per fluid particle of the step: held by an inlet
    std::vector<std::array<double, 3>> body_force_;

    double mach_ = 0.0, density_deviation_ = 0.0;
    std::vector<double> deviation_work_;  // density_deviation_detail()'s |rho/rho0 - 1| per fluid particle (check_bulk_mach(): the speeds)
    double time_ = 0.0;
    double outflow_mass_ = 0.0, injected_mass_ = 0.0;
    double dt_ = 0.0;
    std::size_t steps_ = 0;
    std::uint64_t interactions_ = 0;
};

}  // namespace debrisflow
