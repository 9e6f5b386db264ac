#pragma once
// Helpers shared by the tests of whole cases: load a case from data-samples/, override its
// resolution, run it in-process.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <string>

#include "debrisflow/core/solver.hpp"
#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "debrisflow/scenarios/run_case.hpp"
#include "debrisflow/reporting/design_loads.hpp"
#include "test_paths.hpp"

namespace debrisflow::test {

/// Whether a run's summary warns that its structures' loads were computed above Mach
/// kLoadMachWarning (it should exactly when the run went that fast and the flow pushed on one).
inline bool warned_of_loads(const RunSummary& j) {
    return std::any_of(j.warnings.begin(), j.warnings.end(),
                       [](const std::string& w) { return w.find("the flow pushed on ") != std::string::npos; });
}

/// Loads a case file; dp > 0 overrides numerics.dp the way `--set numerics.dp=...` does (the
/// sound speed, wall layers and every check follow from the case).
inline CaseDefinition load_sample(const std::string& rel, double dp = 0.0) {
    std::vector<std::string> overrides;
    if (dp > 0.0) {
        std::ostringstream o;
        o.precision(17);
        o << "numerics.dp=" << dp;
        overrides.push_back(o.str());
    }
    return load_case(sample(rel), overrides);
}

inline std::unique_ptr<Solver> make_solver(const CaseDefinition& c) {
    return std::make_unique<Solver>(c.solver, build_particles(c), static_cast<int>(c.body_names().size()));
}

/// The time integrators (docs/model.md §9, §9.5): the verification tests that loop over them
/// check the same references under both.
inline constexpr std::array<Integrator, 2> kIntegrators{Integrator::Symplectic, Integrator::Leapfrog};
inline std::string name(Integrator i) { return integrators().name_of(i); }

/// The override `physics.gravity=[...]` of 9.81 m/s2 tilted by theta_deg about y: a bed in the
/// x-y plane then slopes down along +x at theta_deg (the periodic slope cases).
/// The mass-weighted mean velocity of the fluid along x (a layer's speed along a slope whose
/// gravity is tilted in the x-z plane).
inline double mean_fluid_velocity_x(const ParticleSet& ps) {
    double m = 0, mu = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) {
            m += ps.mass[i];
            mu += ps.mass[i] * ps.vx[i];
        }
    return mu / m;
}

inline std::string gravity_tilted(double theta_deg) {
    const double t = theta_deg * 3.14159265358979323846 / 180.0;
    std::ostringstream o;
    o.precision(10);
    o << "physics.gravity=[" << 9.81 * std::sin(t) << ", 0.0, " << -9.81 * std::cos(t) << "]";
    return o.str();
}

/// Fluid at rest in a tank: its free surface (the top fluid layer plus half a spacing) and its
/// largest particle speed.
struct TankState {
    double surface = 0.0, max_speed = 0.0;
};
inline TankState tank_state(const ParticleSet& ps, double dp) {
    double ztop = 0.0, umax = 0.0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) {
            ztop = std::max(ztop, double(ps.z[i]));
            umax = std::max(umax, std::sqrt(double(ps.vx[i]) * ps.vx[i] + double(ps.vy[i]) * ps.vy[i] + double(ps.vz[i]) * ps.vz[i]));
        }
    return {ztop + 0.5 * dp, umax};
}

/// Options of a run without progress output into `out`.
inline RunOptions quiet(const std::string& out, bool resume = false, const std::atomic<bool>* stop = nullptr) {
    RunOptions o;
    o.out_dir = out;
    o.progress = false;
    o.resume = resume;
    o.stop = stop;
    return o;
}

/// A slab of water 0.2 m thick moving at u along x through a box periodic in x and y (1 x 0.6 m),
/// without gravity (nothing acts on it: it keeps its speed), with a section "X" across the flow
/// at x = 0.5 m sampled every 0.1 s (two particle rows cross it per interval at u = 1 m/s).
inline std::string uniform_flow_case(double u, double end_time) {
    std::ostringstream s;
    s << R"([case]
name = "uniform_periodic_flow"
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.6, 1.0]
periodic = ["x", "y"]
[physics]
gravity = [0.0, 0.0, 0.0]
[material]
rho0 = 1000.0
rheology = "newtonian"
mu = 1.0e-3
[sound]
speed = 20.0
[numerics]
dp = 0.05
[[fluid]]
min = [0.0, 0.0, 0.3]
max = [1.0, 0.6, 0.5]
velocity = [)" << u << R"(, 0.0, 0.0]
[[section]]
name = "X"
line = [[0.5, 0.0], [0.5, 0.6]]
[monitors]
interval = 0.1
[output]
end_time = )" << end_time << R"(
interval = 0.1
snapshots = false
)";
    return s.str();
}

/// Steps until time >= t_end, calling on_step after every step.
inline void run_until(Solver& s, double t_end, const std::function<void(const Solver&)>& on_step = {}) {
    while (s.time() < t_end) {
        s.step();
        if (on_step) on_step(s);
    }
}

}  // namespace debrisflow::test
