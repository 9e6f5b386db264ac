#include "bench.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "debrisflow/core/parallel.hpp"
#include "debrisflow/core/solver.hpp"
#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/synthetic_catchment.hpp"

extern char** environ;

namespace debrisflow {

namespace fs = std::filesystem;

namespace {

constexpr const char* kBox = "dam_break_3d";
constexpr const char* kTerrain = "terrain_synth_cancia_scale";
// the same case with the leapfrog integrator (one force evaluation per step, docs/model.md §9.5)
constexpr const char* kTerrainLeapfrog = "terrain_synth_cancia_scale_leapfrog";

// The classic 3D dam break with an obstacle: tank 1.6 x 0.67 x 0.4 m (4 layers of boundary
// particles, open top), water column 0.4 x 0.67 x 0.3 m against x = 0, square column
// 0.12 x 0.12 m (full height) with its corner at x = 0.9, y = 0.24; Cs = 10 sqrt(g 0.3).
// "newtonian": water with artificial viscosity 0.01; "modified_hbp": the sand-flume parameters
// of docs/model.md §13 case 2.
std::string box_case(double dp, const std::string& rheology) {
    std::ostringstream s;
    s.precision(17);
    const double t = 4 * dp;
    s << "[case]\nname = \"" << kBox << "\"\n[domain]\nmin = [" << -t - dp << ", " << -t - dp << ", " << -t - dp
      << "]\nmax = [" << 1.6 + t + dp << ", " << 0.67 + t + dp << ", 0.8]\n"
      << "[sound]\nspeed = " << 10.0 * std::sqrt(9.81 * 0.3) << "\n"
      << "[numerics]\ndp = " << dp << "\ncoef_h = 1.73\nkernel = \"wendland\"\n";
    if (rheology == "newtonian")
        s << "artificial_viscosity = 0.01\n[material]\nrho0 = 1000.0\nrheology = \"newtonian\"\nmu = 1.0e-3\n";
    else
        s << "[material]\nrho0 = 1379.0\nrheology = \"modified_hbp\"\nmu = 0.02\nn = 1.05\nm = 100.0\nphi_deg = 35.0\n";
    s << "[[wall]]\nname = \"tank\"\ntype = \"tank\"\nmin = [0.0, 0.0, 0.0]\nmax = [1.6, 0.67, 0.4]\nlayers = 4\n"
      << "[[wall]]\nname = \"column\"\nmin = [0.9, 0.24, 0.0]\nmax = [1.02, 0.36, 0.4]\n"
      << "[[fluid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.4, 0.67, 0.3]\nhydrostatic = true\n"
      << "[output]\nend_time = 1.0\ninterval = 0.1\n";
    return s.str();
}

// A synthetic valley at the scale of the Cancia field event (docs/model.md §13 case 3): 2.1 km
// of thalweg (700 m at 30 deg, 700 m at 15 deg, a 400 m fan at 7 deg, 300 m at 3 deg), 1 m DEM
// cells, a channel 20 m in half-width and 8 m deep; the area of interest a 2.1 km x 160 m
// corridor along it; 3 m of debris released over 240 m x 40 m of the upper channel (about
// 28,800 m3); the field-case material; dp = 0.7 m.
CatchmentParams terrain_params() {
    CatchmentParams p;
    p.cell = 1.0;
    p.width = 400.0;
    p.upper_length = 700.0;
    p.upper_slope_deg = 30.0;
    p.middle_length = 700.0;
    p.middle_slope_deg = 15.0;
    p.fan_length = 400.0;
    p.fan_slope_deg = 7.0;
    p.village_length = 300.0;
    p.village_slope_deg = 3.0;
    p.channel_half_width = 20.0;
    p.channel_depth = 8.0;
    return p;
}

std::string terrain_case(const std::string& dem_file, const std::string& name) {
    const CatchmentParams p = terrain_params();
    const double x0 = p.x0, yc = p.y0 + 0.5 * p.width;
    const double length = p.upper_length + p.middle_length + p.fan_length + p.village_length;
    std::ostringstream s;
    s.precision(12);
    s << "# " << name << ": a terrain record of `debrisflow bench` (app/bench.cpp, docs/performance.md)\n"
      << "[case]\nname = \"" << name << "\"\n"
      << "[terrain]\ndem = \"" << dem_file << "\"\naoi = [" << x0 << ", " << yc - 80 << ", " << x0 + length << ", "
      << yc + 80 << "]\nheadroom = 30.0\noutflow = true\n"
      << "[release]\npolygon = [[" << x0 + 20 << ", " << yc - 20 << "], [" << x0 + 260 << ", " << yc - 20 << "], ["
      << x0 + 260 << ", " << yc + 20 << "], [" << x0 + 20 << ", " << yc + 20 << "]]\ndepth = 3.0\n"
      << "[material]\nrho0 = 2000.0\nrheology = \"modified_hbp\"\nmu = 97.0\nn = 1.05\nm = 0.15\nphi_deg = 20.0\nc = 4000.0\n"
      << "[numerics]\ndp = 0.7\ndt_max = 0.02\n" << (name == kTerrainLeapfrog ? "integrator = \"leapfrog\"\n" : "")
      << "[monitors]\ninterval = 1.0\n"
      << "[output]\nend_time = 450.0\ninterval = 10.0\nseries_every_steps = 10\n";
    return s.str();
}

double peak_rss_bytes() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return 1024.0 * static_cast<double>(u.ru_maxrss);  // kilobytes on Linux
}

long minor_faults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

std::string bench_dir() {
    const fs::path d = fs::temp_directory_path() / ("debrisflow_bench_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d.string();
}

}  // namespace

std::vector<std::string> write_bench_cases(const std::string& dir) {
    fs::create_directories(dir);
    std::vector<std::string> out;
    for (const char* r : {"newtonian", "modified_hbp"}) {
        const std::string path = (fs::path(dir) / (std::string(kBox) + "_" + r + ".toml")).string();
        write_file_atomic(path, box_case(0.0085, r));
        out.push_back(path);
    }
    const std::string dem = std::string(kTerrain) + ".tif";
    write_geotiff((fs::path(dir) / dem).string(), synthetic_catchment(terrain_params()), "elevation [m]");
    out.push_back((fs::path(dir) / dem).string());
    for (const char* name : {kTerrain, kTerrainLeapfrog}) {
        const std::string path = (fs::path(dir) / (std::string(name) + ".toml")).string();
        write_file_atomic(path, terrain_case(dem, name));
        out.push_back(path);
    }
    return out;
}

BenchRecord run_bench_record(const std::string& name, double dp, const std::string& rheology, const BenchOptions& o) {
    set_thread_count(o.threads);
    const auto t_setup = std::chrono::steady_clock::now();
    const bool terrain = name == kTerrain || name == kTerrainLeapfrog;
    if (!terrain && name != kBox) throw std::invalid_argument("bench: unknown record '" + name + "'");
    const std::string dir = bench_dir();
    CaseDefinition c;
    if (terrain) {
        const std::string dem = std::string(kTerrain) + ".tif";
        write_geotiff((fs::path(dir) / dem).string(), synthetic_catchment(terrain_params()), "elevation [m]");
        c = parse_case(terrain_case(dem, name), (fs::path(dir) / (name + ".toml")).string());
    } else {
        c = parse_case(box_case(dp, rheology), (fs::path(dir) / "box.toml").string());
    }
    Solver s(c.solver, build_particles(c), static_cast<int>(c.body_names().size()));
    c.terrain.reset();  // the scene's copy of the particles is not needed any more
    const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
    fs::remove_all(dir);
    // the untimed warm-up into the flowing phase
    if (terrain)
        while (s.time() < o.terrain_warmup_s) s.step();
    else
        for (int k = 0; k < o.warmup; ++k) s.step();
    const int steps = terrain ? o.terrain_steps : o.steps;
    const std::uint64_t i0 = s.interactions();
    const double sim0 = s.time();
    const long f0 = minor_faults();
    std::size_t dynamic_particles = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
        s.step();
        dynamic_particles += s.particles().size();
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    BenchRecord r;
    r.case_name = name;
    r.rheology = rheology;
    r.dp = c.solver.dp;
    r.threads = thread_count();
    r.fluid_particles = s.fluid_count();
    r.static_particles = s.boundary().size();
    r.particles = r.fluid_particles + r.static_particles;
    r.steps = static_cast<std::size_t>(steps);
    r.warmup_time_s = sim0;
    r.fluid_particle_steps_per_s = double(r.fluid_particles) * steps / sec;
    r.particle_steps_per_s = double(dynamic_particles) / sec;  // the particles each step works on
    r.interactions_per_s = double(s.interactions() - i0) / sec;
    r.bytes_per_particle = s.bytes_per_particle();
    r.bytes_per_static_particle = s.bytes_per_static_particle();
    r.setup_s = setup;
    r.peak_rss_bytes = peak_rss_bytes();
    r.mean_dt_s = (s.time() - sim0) / steps;
    r.est_wall_s_450 = 450.0 / ((s.time() - sim0) / sec);
    r.page_faults_per_step = double(minor_faults() - f0) / steps;
    return r;
}

std::string bench_record_json(const BenchRecord& r) {
    const nlohmann::json j{{"case", r.case_name},
                           {"dp", r.dp},
                           {"rheology", r.rheology},
                           {"threads", r.threads},
                           {"fluid_particles", r.fluid_particles},
                           {"particles", r.particles},
                           {"static_particles", r.static_particles},
                           {"steps", r.steps},
                           {"warmup_time_s", r.warmup_time_s},
                           {"fluid_particle_steps_per_s", r.fluid_particle_steps_per_s},
                           {"particle_steps_per_s", r.particle_steps_per_s},
                           {"interactions_per_s", r.interactions_per_s},
                           {"bytes_per_particle", r.bytes_per_particle},
                           {"bytes_per_static_particle", r.bytes_per_static_particle},
                           {"setup_s", r.setup_s},
                           {"peak_rss_bytes", r.peak_rss_bytes},
                           {"mean_dt_s", r.mean_dt_s},
                           {"est_wall_s_450", r.est_wall_s_450},
                           {"page_faults_per_step", r.page_faults_per_step}};
    return j.dump();
}

BenchRecord bench_record_from_json(const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text);
    BenchRecord r;
    r.case_name = j.at("case");
    r.dp = j.at("dp");
    r.rheology = j.at("rheology");
    r.threads = j.at("threads");
    r.fluid_particles = j.at("fluid_particles");
    r.particles = j.at("particles");
    r.static_particles = j.at("static_particles");
    r.steps = j.at("steps");
    r.warmup_time_s = j.at("warmup_time_s");
    r.fluid_particle_steps_per_s = j.at("fluid_particle_steps_per_s");
    r.particle_steps_per_s = j.at("particle_steps_per_s");
    r.interactions_per_s = j.at("interactions_per_s");
    r.bytes_per_particle = j.at("bytes_per_particle");
    r.bytes_per_static_particle = j.at("bytes_per_static_particle");
    r.setup_s = j.at("setup_s");
    r.peak_rss_bytes = j.at("peak_rss_bytes");
    r.mean_dt_s = j.at("mean_dt_s");
    r.est_wall_s_450 = j.at("est_wall_s_450");
    r.page_faults_per_step = j.at("page_faults_per_step");
    return r;
}

std::vector<BenchRecord> run_bench(const BenchOptions& o) {
    struct Job {
        std::string name, rheology;
        double dp;
    };
    std::vector<Job> jobs;
    if (o.box)
        for (double dp : o.dps)
            for (const auto& rh : o.rheologies) jobs.push_back({kBox, rh, dp});
    if (o.terrain)
        for (const char* name : {kTerrain, kTerrainLeapfrog}) jobs.push_back({name, "modified_hbp", 0.7});
    std::vector<BenchRecord> out;
    for (const Job& job : jobs) {
        const std::string file = (fs::temp_directory_path() / ("debrisflow_bench_record_" + std::to_string(getpid()) + ".json")).string();
        std::vector<std::string> args{o.executable, "bench", "--record", job.name, "--record-out", file,
                                      "--threads", std::to_string(o.threads), "--steps", std::to_string(o.steps),
                                      "--warmup", std::to_string(o.warmup), "--terrain-steps", std::to_string(o.terrain_steps),
                                      "--terrain-warmup", std::to_string(o.terrain_warmup_s), "--rheology", job.rheology};
        std::ostringstream dp;
        dp.precision(17);
        dp << job.dp;
        args.insert(args.end(), {"--dp", dp.str()});
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t pid = 0;
        if (posix_spawn(&pid, o.executable.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
            throw std::runtime_error("bench: cannot start " + o.executable);
        int status = 0;
        waitpid(pid, &status, 0);
        std::ifstream in(file);
        std::stringstream text;
        text << in.rdbuf();
        fs::remove(file);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || text.str().empty())
            throw std::runtime_error("bench: the record " + job.name + " failed");
        const BenchRecord r = bench_record_from_json(text.str());
        std::cout << r.case_name << " dp=" << r.dp << " " << r.rheology << " threads=" << r.threads << ": "
                  << r.fluid_particles << " fluid + " << r.static_particles << " boundary, " << r.steps
                  << " steps after t = " << r.warmup_time_s << " s: " << r.fluid_particle_steps_per_s / 1e6
                  << " M fluid particle-steps/s, " << r.interactions_per_s / 1e6 << " M interactions/s, "
                  << r.bytes_per_particle << " bytes/particle, " << r.bytes_per_static_particle
                  << " bytes/static particle, setup " << r.setup_s << " s, peak RSS " << r.peak_rss_bytes / 1048576.0
                  << " MiB, dt " << r.mean_dt_s << " s, 450 s of flow in " << r.est_wall_s_450 / 3600.0 << " h, "
                  << r.page_faults_per_step << " page faults/step" << std::endl;
        out.push_back(r);
    }
    return out;
}

}  // namespace debrisflow
