#pragma once
// Runs a case: builds particles, steps the solver to end_time, writes snapshots (.vtp + .pvd),
// the time series (timeseries.csv) and summary.json into the output folder, with progress
// (simulated time, steps/s, ETA) on stderr.
#include <atomic>
#include <ostream>
#include <string>

#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/scenarios/memory_limit.hpp"

namespace debrisflow {

struct RunOptions {
    std::string out_dir;
    int threads = 0;        // 0: OpenMP default
    bool progress = true;   // progress lines on stderr
    bool resume = false;    // continue from out_dir/checkpoint.bin if it is there
    /// Set (e.g. by a SIGINT handler) to stop after the current step with a checkpoint.
    const std::atomic<bool>* stop = nullptr;
    /// Written (atomically, JSON: time, end time, steps/s, ETA) every couple of seconds when set.
    std::string progress_file;
    /// A checkpoint also at least every this many wall-clock seconds (0: only at snapshots).
    double checkpoint_wall_s = 120.0;
    /// The program and its version, recorded in summary.json and the report.
    std::string program = "debrisflow";
};

struct RunResult {
    bool ok = true;
    bool interrupted = false;  // stopped on request; resumable
    std::string error;  // for a failed (unstable) run
    std::size_t steps = 0;
    double time = 0.0;
    double wall_seconds = 0.0;
    std::size_t fluid_particles = 0, boundary_particles = 0;
    double mass_start = 0.0, mass_end = 0.0;
};

/// Prints what a terrain case builds (particle counts, release volumes, structures, warnings).
void describe_scene(const CaseDefinition& c, std::ostream& out);

/// Throws CaseError / std::runtime_error on bad input or I/O failure; an unstable run returns
/// ok = false after writing the last good state and a summary with status "unstable".
/// A checkpoint (checkpoint.bin) is written at every snapshot and on a stop request.
RunResult run_case(const CaseDefinition& c, const RunOptions& options);

}  // namespace debrisflow
