#pragma once
// Helpers shared by the verification tests: load a case from data-samples/, override its
// resolution, run it in-process.
#include <functional>
#include <memory>
#include <string>

#include "debrisflow/core/solver.hpp"
#include "debrisflow/scenarios/case_file.hpp"

namespace debrisflow::test {

/// Path of a file under data-samples/ (DEBRISFLOW_SAMPLES is set by CMake).
inline std::string sample(const std::string& rel) { return std::string(DEBRISFLOW_SAMPLES) + "/" + rel; }

/// Loads a case file; dp > 0 overrides numerics.dp (the sound speed and walls follow the case).
inline CaseDefinition load_sample(const std::string& rel, double dp = 0.0) {
    CaseDefinition c = load_case(sample(rel));
    if (dp > 0.0) {
        c.solver.dp = dp;
        for (auto& w : c.walls)
            if (w.type == WallBlock::Type::Tank)
                w.layers = static_cast<int>(std::ceil(2.0 * c.solver.h() / dp));
    }
    return c;
}

inline std::unique_ptr<Solver> make_solver(const CaseDefinition& c) {
    return std::make_unique<Solver>(c.solver, build_particles(c), static_cast<int>(c.body_names().size()));
}

/// Steps until time >= t_end, calling on_step after every step.
inline void run_until(Solver& s, double t_end, const std::function<void(const Solver&)>& on_step = {}) {
    while (s.time() < t_end) {
        s.step();
        if (on_step) on_step(s);
    }
}

}  // namespace debrisflow::test
