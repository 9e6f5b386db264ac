#pragma once
// The fluid a terrain run adds after its start (docs/case-file.md "Surges" and "Inflow
// hydrographs"): further surges ([[surge]]) at their start times, and the slabs of inflow
// hydrographs ([[inflow]]). The run loop asks after every step; what is added goes to the
// solver, the monitors and the rest watch through one callback. The state (which surges have
// started, each inflow's slabs and particles) goes into the checkpoint, and a resumed run adds
// the same particles at the same steps as an uninterrupted one.
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/core/solver.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "debrisflow/scenarios/case_file.hpp"

namespace debrisflow {

class FluidSources {
public:
    /// Nothing started yet; a box case has no sources.
    explicit FluidSources(const CaseDefinition& c);
    /// On resume from a checkpoint at time t with the inflow counters of save(); `where` names
    /// the checkpoint in errors.
    void resume(double t, const std::vector<double>& inflow_counters, const std::string& where);
    /// Particles the sources have added so far (each weighs rho0 dp^3).
    std::size_t added_particles() const;
    /// The inlet buffers the solver holds as pistons (Solver::InletHold), one per inflow.
    std::vector<Solver::InletHold> inlet_holds() const;

    using Add = std::function<void(const ParticleSet&)>;
    /// After a step that reached time t, with the particles as they are: starts the surges that
    /// are due and lets in the inflow slabs that are due, through `add`. A surge placed on
    /// debris still there is warned about (into `warnings`, and `progress` if given).
    void after_step(double t, const ParticleSet& now, const Add& add, std::vector<std::string>& warnings,
                    std::ostream* progress);
    /// Whether fluid is still to come before `end_time` (a run does not end at rest before it).
    bool pending(double end_time) const;
    /// The inflow counters for the checkpoint (slabs, particles per inflow).
    std::vector<double> save() const;
    /// The surges and inflows in the summary at time t (their volumes join release_volume_m3;
    /// an inflow that fell behind its hydrograph is warned about).
    void summarise(double t, RunSummary& sum) const;

private:
    struct InflowState {
        std::size_t slabs = 0, particles = 0;
    };
    const CaseDefinition& c_;
    std::size_t n_surges_ = 0, n_inflows_ = 0;
    std::vector<char> surge_started_;
    std::vector<InflowState> inflow_;
    std::vector<std::vector<std::array<double, 3>>> places_;  // each inflow's band places, local coordinates
    double particle_volume_ = 0;

    void start_surges(double t, const ParticleSet& now, const Add& add, std::vector<std::string>& warnings,
                      std::ostream* progress);
    void feed_inflows(double t, const ParticleSet& now, const Add& add);
};

}  // namespace debrisflow
