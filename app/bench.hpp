#pragma once
#include <string>
#include <vector>

namespace debrisflow {

struct BenchRecord {
    std::string case_name, rheology;
    double dp = 0;
    int threads = 0;
    std::size_t fluid_particles = 0, particles = 0, steps = 0;
    double fluid_particle_steps_per_s = 0, particle_steps_per_s = 0, interactions_per_s = 0, bytes_per_particle = 0;
};

/// The classic 3D dam break with an obstacle (see docs/performance.md), run for `steps` steps
/// after `warmup` steps, at each dp and rheology.
std::vector<BenchRecord> run_bench(const std::vector<double>& dps, const std::vector<std::string>& rheologies,
                                   int threads, int steps, int warmup);

}  // namespace debrisflow
