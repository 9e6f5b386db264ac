#pragma once
// Running a scenario matrix: one folder per group under the output folder, each a normal run
// folder (resumable: a finished group is not run again, an interrupted one continues from its
// checkpoint), groups run N at a time as separate processes, then the comparison
// (comparison.csv/.json), the difference maps and the matrix report. The same layout serves a
// cluster: emit_slurm() writes a job array that runs one group per task, collect_matrix()
// builds the comparison from the finished folders.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "debrisflow/scenarios/matrix.hpp"
#include "debrisflow/scenarios/run_case.hpp"

namespace debrisflow {

struct MatrixRunOptions {
    std::string out_dir;
    int jobs = 1;              // groups at a time
    int threads = 0;           // per group (0: cores / jobs)
    std::string executable;    // this program (the children run `matrix ... --group G`)
    bool progress = true;
    const std::atomic<bool>* stop = nullptr;
};

/// "completed", "interrupted", "unstable", "running"/"pending" (no summary yet) for a group folder.
std::string group_status(const std::string& group_dir);

/// Runs one group in this process (continuing from its checkpoint if there is one).
RunResult run_group(const MatrixDefinition& m, const std::string& group, const std::string& out_dir, int threads,
                    const std::atomic<bool>* stop, bool progress, const std::string& program = "debrisflow");

/// Runs every group that is not completed, then collect_matrix(). Returns the process exit code:
/// 0 all completed, 130 stopped (Ctrl-C / kill; finished groups stay), 3 a group failed.
int run_matrix(const MatrixDefinition& m, const MatrixRunOptions& options);

/// A running group's wall time so far and its own ETA (from its progress file) [s].
struct GroupPace {
    double elapsed_s = 0, eta_s = 0;
};

/// The matrix's overall ETA [s]: the running groups' own ETAs plus the waiting groups at a
/// group's wall time (the mean of the groups finished in this run, else of the running groups'
/// elapsed + ETA), that work shared among `jobs`, and never less than the longest running ETA.
/// None while nothing gives a group's wall time.
std::optional<double> matrix_eta(const std::vector<GroupPace>& running, std::size_t waiting,
                                 const std::vector<double>& finished_wall_s, int jobs);

/// matrix.json in the output folder: the matrix definition the collection needs.
void write_matrix_manifest(const MatrixDefinition& m, const std::string& out_dir);
MatrixDefinition read_matrix_manifest(const std::string& out_dir);

/// Reads every group's summary.json, writes comparison.json, comparison.csv, the difference maps
/// (differences/<group>_minus_<baseline>_{deposit_depth,max_depth}.tif) and report/matrix.html.
/// Returns the path of the report.
/// `unfinished` (if given) gets the groups that did not complete (interrupted, unstable, missing).
std::string collect_matrix(const std::string& out_dir, std::vector<std::string>* unfinished = nullptr);

/// Writes OUT/slurm.sh (a job array, one group per task) and matrix.json; returns the script path.
std::string emit_slurm(const MatrixDefinition& m, const std::string& out_dir, const std::string& executable, int threads);

}  // namespace debrisflow
