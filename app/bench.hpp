#pragma once
// `debrisflow bench`: the engine's speed at stated sizes and threads (docs/performance.md).
//   dam_break_3d      the classic 3D dam break with an obstacle, at each dp and rheology;
//   terrain_synth_cancia_scale  a flow on a synthetic valley at the scale of the Cancia field
//                     event (terrain_bench_params() and docs/performance.md), dp = 0.7 m;
//   terrain_synth_cancia_scale_leapfrog  the same with the leapfrog integrator (one force
//                     evaluation per step, docs/model.md §9.5).
// Each record runs in a process of its own (so its peak RSS is its own), times a window of the
// flowing phase after an untimed warm-up, and reports per-second rates, memory and the wall time
// 450 s of flow would take at the measured step rate and time step.
#include <string>
#include <vector>

namespace debrisflow {

struct BenchRecord {
    std::string case_name, rheology;
    double dp = 0;
    int threads = 0;
    std::size_t fluid_particles = 0, particles = 0, static_particles = 0, steps = 0;
    double warmup_time_s = 0;  // simulated time before the timed window [s]
    double fluid_particle_steps_per_s = 0, particle_steps_per_s = 0, interactions_per_s = 0;
    double bytes_per_particle = 0, bytes_per_static_particle = 0;
    double setup_s = 0;          // building the particles and the solver [s]
    double peak_rss_bytes = 0;   // of the record's process
    double mean_dt_s = 0;        // over the timed window
    double est_wall_s_450 = 0;   // 450 s of flow at the timed window's step rate and time step
    double page_faults_per_step = 0;  // minor page faults per timed step
};

struct BenchOptions {
    std::vector<double> dps{0.017, 0.0085, 0.005};
    std::vector<std::string> rheologies{"newtonian", "modified_hbp"};
    int threads = 0;
    int steps = 10;            // timed steps per box record
    int warmup = 100;          // untimed steps first (box records)
    bool box = true, terrain = true;
    int terrain_steps = 40;         // timed steps of the terrain record
    double terrain_warmup_s = 2.0;  // simulated time before them [s]
    std::string executable;    // this program: each record runs as `bench --record ...`
};

/// Runs every record, each in a child process; prints a line per record.
std::vector<BenchRecord> run_bench(const BenchOptions& o);

/// Runs one record in this process: `name` is "dam_break_3d", "terrain_synth_cancia_scale" or
/// "terrain_synth_cancia_scale_leapfrog".
BenchRecord run_bench_record(const std::string& name, double dp, const std::string& rheology, const BenchOptions& o);

/// Writes the bench geometries as case files (and the terrain record's DEM) into dir, so
/// `debrisflow run` can be compared with the bench; returns the paths written.
std::vector<std::string> write_bench_cases(const std::string& dir);

std::string bench_record_json(const BenchRecord& r);
BenchRecord bench_record_from_json(const std::string& text);

}  // namespace debrisflow
