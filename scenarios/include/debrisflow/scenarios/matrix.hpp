#pragma once
// Scenario matrices (docs/matrix.md): a base scenario and the groups to run from it, either
//  (a) all subsets of candidate structures, named <prefix>0.. in the order of docs/model.md
//      (none; each alone; pairs; ...; all: G0 none, G1 Dam1, ..., G7 Dam1+2+3),
//  (b) an explicit list of named groups, each naming the optional structures it keeps, or
//  (c) a sweep over one scenario value (any `--set` key, e.g. physics.slope_deg).
// Structures of the base that no group names as optional are in every group.
#include <string>
#include <vector>

#include "debrisflow/reporting/comparison.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "debrisflow/scenarios/case_file.hpp"

namespace debrisflow {

struct MatrixGroup {
    std::string name;
    std::vector<std::string> structures;  // optional structures this group keeps
    std::vector<std::string> overrides;   // table.key=value set in this group
    std::string label;                    // e.g. "Dam1+Dam3" or "physics.slope_deg = 50"
    // the inputs fingerprint of its scenario (CaseDefinition::inputs_fingerprint) when load_matrix()
    // checked the groups; kept in the folder's matrix.json, so that `--collect` tells a group's own
    // run from another's
    std::string inputs;
};

/// One criterion of the ranking: a comparison column, smaller first (or larger with "-" before it).
struct RankKey {
    std::string column;
    bool descending = false;
};

struct MatrixDefinition {
    std::string source;     // the matrix file
    std::string name;
    std::string base;       // base scenario (absolute or relative to the working directory)
    std::string kind;       // "subsets", "groups" or "sweep"
    std::vector<std::string> optional;  // every structure some group may leave out
    std::vector<MatrixGroup> groups;
    std::string baseline;   // group the others are compared with
    std::vector<RankKey> rank;  // empty: the default (protected zone, then the last section's Qm)
    std::vector<std::string> overrides;  // applied to every group (command line --set)
    double max_memory_bytes = 0;  // each group's memory limit (0: the memory available when it loads)
    // the matrix file, and every file a group's scenario reads when load_matrix() checked the
    // groups: what the output folder must not hold (check_out_dir_holds_no_input())
    std::vector<std::string> input_files;
};

/// All subsets of `candidates` in docs/model.md's order: by size, then lexicographically by position.
std::vector<MatrixGroup> subset_groups(const std::vector<std::string>& candidates, const std::string& prefix);

/// Parses a matrix file; errors (CaseError) name the file and key. Every group's scenario is
/// loaded once to check it.
MatrixDefinition load_matrix(const std::string& path, const std::vector<std::string>& overrides = {},
                             bool check_groups = true, double max_memory_bytes = 0);

/// The group of that name; a CaseError naming the matrix file and listing its groups if none.
const MatrixGroup& find_group(const MatrixDefinition& m, const std::string& name);
/// The scenario of one group.
CaseDefinition group_case(const MatrixDefinition& m, const MatrixGroup& g);

/// The comparison table (one row per group: Qm and t0 per section, peak force and pressure per
/// structure, retained volumes, areas, deposit, run-out), each row's change against the baseline
/// and the ranking. `summaries[k]` is the summary of m.groups[k] (status "missing" if it has none).
Comparison compare_groups(const MatrixDefinition& m, const std::vector<RunSummary>& summaries);

}  // namespace debrisflow
