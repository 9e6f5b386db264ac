#pragma once
// Checkpoints: the fluid particles, the densities of the boundary particles that have changed
// (the rest of the boundary is rebuilt from the case) and the clock, written atomically at every
// snapshot, so an interrupted run (Ctrl-C, kill, a crash) resumes from the last one and continues
// bit-identically (the solver's other arrays are recomputed from the particles every step).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/core/particles.hpp"
#include "debrisflow/core/solver.hpp"

namespace debrisflow {

struct Checkpoint {
    ParticleSet particles;  // the fluid (the boundary is rebuilt from the case)
    std::vector<std::pair<std::uint32_t, Real>> boundary_density;  // (id, density) where it has changed
    BoundarySelection boundary_selection;  // the boundary particles the solver works on next to the fluid
    double time = 0.0;
    std::size_t steps = 0;
    double last_dt = 0.0;  // the last step's dt (the leapfrog integrator's next step needs it)
    double next_output = 0.0;
    double outflow_mass = 0.0;  // fluid mass removed through open boundaries so far [kg]
    std::vector<std::pair<double, std::string>> snapshots;  // the .pvd entries so far
    std::uint64_t initial_fluid = 0;  // fluid particles at the start of the run
    std::string monitors;             // the monitors' state (RunMonitors::save), saved with the particles
    std::vector<double> watch;        // the run watch's state (RunWatch::save)
    std::vector<double> inflows;      // slabs each inflow has let in so far
    std::vector<std::string> physics; // "key = value" of the model it ran with (physics_fingerprint),
                                      // then the scene's lines (scene_fingerprint; absent before 2026-12-25)
};

/// The model parameters a run's results depend on, one "key = value" line each (the solver's
/// configuration: dp, h, rho0, Cs, gravity, the law and its parameters, the numerics): stored in
/// the checkpoint and compared on resume.
std::vector<std::string> physics_fingerprint(const SolverConfig& s);

/// The scene a run was built from, one line per body of boundary particles (its name, its
/// particle count and a hash of their positions: the DEM, the area of interest, each structure)
/// and one for the release's fluid (count and hash), each starting with kSceneLine. `built` is
/// the particle set as built from the case, before a checkpoint's fluid replaces it; `names`
/// the bodies' names by body id (CaseDefinition::body_names()).
inline constexpr const char* kSceneLine = "scene: ";
std::vector<std::string> scene_fingerprint(const ParticleSet& built, const std::vector<std::string>& names);
/// What differs between the scene lines stored in a checkpoint and those of the case now
/// ("" if nothing, or if the checkpoint holds none: written before scenes were stored).
std::string scene_changes(const std::vector<std::string>& stored, const std::vector<std::string>& now);

void write_checkpoint(const std::string& path, const Checkpoint& c);
/// Throws std::runtime_error naming the file if it is missing, truncated, of another version or
/// fails its checksum (FNV-1a over the whole payload).
Checkpoint read_checkpoint(const std::string& path);

}  // namespace debrisflow
