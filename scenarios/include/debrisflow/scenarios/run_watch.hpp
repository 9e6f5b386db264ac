#pragma once
// What the run loop watches from step to step (docs/case-file.md [output]): the compressibility
// of the flow (the largest Mach number |u|max / Cs and density deviation |rho/rho0 - 1| so far;
// weakly compressible SPH assumes Mach <= 0.1, density errors go as Mach^2) and whether the
// debris has come to rest (its kinetic energy below a fraction of its peak, or every particle
// slower than a speed, for a given time), so a run can end with the deposit at rest.
#include <array>
#include <string>
#include <vector>

#include "debrisflow/core/solver.hpp"
#include "debrisflow/reporting/compressibility_limits.hpp"

namespace debrisflow {

struct RestRule {
    bool stop = false;         // end the run once at rest
    double ke_fraction = 0.01; // at rest below this fraction of the peak kinetic energy (0: not used)
    double speed = 0.0;        // or with every particle slower than this [m/s] (0: not used)
    double duration_s = 2.0;   // for this long
};

class RunWatch {
public:
    RunWatch(RestRule rule, double sound_speed) : rule_(rule), cs_(sound_speed) {}
    /// After every step: t [s], kinetic energy [J], largest particle speed [m/s], the fluid's
    /// density deviation (its `where` in map coordinates, as the warning names it).
    void after_step(double t, double kinetic_energy, double max_speed, const DensityDeviation& density);
    bool at_rest() const { return rest_since_ >= 0 && last_t_ - rest_since_ >= rule_.duration_s; }
    /// When the rest began [s], or a negative value.
    double rest_since() const { return rest_since_; }
    bool should_stop() const { return rule_.stop && at_rest(); }
    /// Fluid was added (a surge, an inflow): the debris is not at rest until it has come to rest again.
    void restart() { rest_since_ = -1; }
    double max_mach() const { return max_speed_ / cs_; }
    double max_density_deviation() const { return worst_.largest; }
    /// The step of the run's largest deviation: its signed value and place (`at_largest`,
    /// `where`), and when [s].
    const DensityDeviation& largest_density_deviation() const { return worst_; }
    double largest_density_deviation_time() const { return worst_t_; }
    /// The largest over the run of each step's 99th percentile of |rho/rho0 - 1|: what the bulk
    /// of the debris was compressed or expanded by.
    double max_density_deviation_p99() const { return max_p99_; }
    /// From when the percentile is counted [s]: 0, or the time of a resume from a checkpoint
    /// written before it was kept (2026-12-24), whose earlier steps it does not know.
    double density_deviation_p99_since() const { return p99_since_; }
    /// The warnings the figures call for (Mach above 0.3, density deviation above 3%).
    std::vector<std::string> warnings() const;

    /// The state, for checkpoints.
    std::vector<double> save() const;
    void load(const std::vector<double>& state);

private:
    RestRule rule_;
    double cs_;
    double max_speed_ = 0, peak_ke_ = 0;
    DensityDeviation worst_;  // of the step with the largest deviation
    double worst_t_ = 0, max_p99_ = 0, p99_since_ = 0;
    double rest_since_ = -1, last_t_ = 0;
};

}  // namespace debrisflow
