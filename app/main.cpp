// debrisflow command line: run a case, report on it, check a case, benchmark the engine, terrain tools.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <sys/prctl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "bench.hpp"
#include "debrisflow/core/simd.hpp"
#include "debrisflow/scenarios/exit_codes.hpp"
#include "version_info.hpp"
#include "debrisflow/scenarios/matrix_run.hpp"
#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/report.hpp"
#include "debrisflow/scenarios/run_case.hpp"
#include "debrisflow/scenarios/folder_lock.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/synthetic_catchment.hpp"

namespace {
std::string version_text() {
    std::ostringstream s;
    s << "debrisflow " << debrisflow::kVersion << "\ncommit " << debrisflow::kCommit << "\nbuild " << debrisflow::kBuildType
      << ", " << __VERSION__ << ", flags " << debrisflow::kBuildFlags << "\nSIMD " << debrisflow::simd::kLanes
      << " single-precision lanes (" << 32 * debrisflow::simd::kLanes << "-bit vectors)";
#ifdef _OPENMP
    s << ", OpenMP " << _OPENMP;
#endif
    return s.str();
}

// What summary.json and the report record as the program that wrote them.
std::string program_text() {
    return std::string("debrisflow ") + debrisflow::kVersion + " (commit " + debrisflow::kCommit + ", " + debrisflow::kBuildType + ")";
}

template <class T>
void print_choices(std::ostream& o, const debrisflow::ChoiceRegistry<T>& r, const std::string& key) {
    o << r.what() << " (" << key << "):\n";
    for (const auto& c : r.choices()) o << "  " << c.name << ": " << c.doc << "\n";
}

// `debrisflow models`: every registry, so users see the names a case file takes.
void print_models(std::ostream& o) {
    using namespace debrisflow;
    
    o << "rheology ([material] rheology; parameters: [material] keys):\n";
    for (const auto& c : rheology_laws().choices()) {
        o << "  " << c.name << ": " << c.doc << "\n    parameters:";
        for (const auto& p : rheology_parameters()) {
            const ParamUse use = c.value->parameters.*p.use;
            if (use != ParamUse::Unused)
                o << " " << p.key << (use == ParamUse::Optional ? " (optional)" : "") << (*p.unit ? std::string(" [") + p.unit + "]" : "");
        }
        o << (c.value->diverges_at_rest(RheologyParams{c.value}) ? "; mu_max required" : "") << "\n";
    }
    print_choices(o, kernels(), "[numerics] kernel");
    print_choices(o, density_diffusions(), "[numerics] density_diffusion");
    print_choices(o, viscous_limits(), "[numerics] viscous_limit");
    print_choices(o, integrators(), "[numerics] integrator");
    print_choices(o, boundary_models(), "[numerics] boundary");
    print_choices(o, viscous_integrations(), "[numerics] viscous_integration");
    print_choices(o, wall_velocities(), "[numerics] wall_velocity");
    // (plain strings in the case file's parser, not registries: docs/case-file.md)
    o << "basal friction law ([basal_friction] law):\n"
         "  none: the bulk rheology meets the bed (no-slip)\n"
         "  voellmy: Voellmy's bed traction, mu p + rho g u^2 / xi (keys mu, xi)\n"
         "  rheology: the bulk law's own traction at the bed's slip rate\n"
         "intensity rule ([maps] intensity_rule):\n"
         "  or: a class where the depth or v h passes its threshold (default)\n"
         "  and: where both do\n";
}

// A matrix file has a [matrix] table (scenarios do not).
bool is_matrix_file(const std::string& path) {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);)
        if (line.rfind("[matrix]", 0) == 0) return true;
    return false;
}

// Ctrl-C / kill: finish the current step, write a checkpoint, stop (a second signal kills).
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int sig) {
    if (g_stop.exchange(true)) {
        std::signal(sig, SIG_DFL);
        std::raise(sig);
    }
}
// SIGINT (Ctrl-C), SIGTERM (kill, a cluster's time limit) and SIGHUP (the terminal or the ssh
// session closing) stop a run at its next step with a checkpoint (exit 130, resumable); a
// second one ends it at once. Caught from the start of `run` and `matrix`, before the case is
// loaded, so that one during the set-up ends with a message too (stopped_in_set_up); a process
// started with them blocked (a batch system's shell) gets them.
void catch_stop_signals() {
    sigset_t stops;
    sigemptyset(&stops);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        std::signal(sig, on_signal);
        sigaddset(&stops, sig);
    }
    sigprocmask(SIG_UNBLOCK, &stops, nullptr);
}
// A stop that came while the case was loaded and checked: nothing has been written yet.
bool stopped_in_set_up(const std::string& out) {
    if (!g_stop.load()) return false;
    std::cerr << "stopped during the set-up, before the first step: nothing was written to " << out
              << "; run the same command again to start\n";
    return true;
}
// The output folder of --out, created up front so that a bad path names the option.
void prepare_out(const std::string& dir) {
    if (dir.empty()) throw std::runtime_error("--out: an empty path; give the output folder");
    std::error_code ec;
    if (std::filesystem::is_symlink(dir, ec) && !std::filesystem::exists(dir, ec))
        throw std::runtime_error("--out " + dir + ": a symbolic link to " + std::filesystem::read_symlink(dir, ec).string() +
                                 ", which does not exist; create that folder or give another");
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        throw std::runtime_error("--out " + dir + ": cannot create the output folder (" +
                                 (ec ? ec.message() : std::string("a file of that name exists")) + ")");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"debrisflow: SPH debris-flow simulation for protective-structure design"};
    app.require_subcommand(1);
    app.footer(debrisflow::exit_code::kHelpText);
    app.set_version_flag("--version", version_text());

    auto* run = app.add_subcommand("run", "Run a case file and write snapshots, time series and summary.json");
    std::string case_path, out_dir;
    int threads = 0;
    bool quiet = false;
    run->add_option("case", case_path, "Case file (TOML)")->required();
    run->add_option("--out", out_dir, "Output folder")->required();
    run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(0, 4096));
    run->add_flag("--quiet", quiet, "No progress output");
    bool resume = false;
    run->add_flag("--resume", resume, "Continue from OUT/checkpoint.bin (written at every snapshot and on Ctrl-C)");
    std::vector<std::string> overrides;
    run->add_option("--set", overrides, "Override a case value: table.key=value (e.g. numerics.dp=0.01; a single table the case leaves out, e.g. [basal_friction], is made)");
    std::string max_memory;  // the same option on run, check and matrix
    const char* max_memory_help =
        "Refuse a case whose estimated memory exceeds this (bytes, or with K/M/G/T, e.g. 8G; default: the memory available)";
    run->add_option("--max-memory", max_memory, max_memory_help);

    auto* bench = app.add_subcommand(
        "bench", "Benchmark: the 3D dam break with an obstacle and a terrain flow at field-event scale (docs/performance.md)");
    debrisflow::BenchOptions bo;
    std::string json_path, record, record_out, cases_dir;
    bool no_box = false, no_terrain = false;
    bench->add_option("--threads", bo.threads, "OpenMP threads")->check(CLI::Range(0, 4096));
    bench->add_option("--dp", bo.dps, "Particle spacings of the dam break [m]")->check(CLI::PositiveNumber);
    bench->add_option("--rheology", bo.rheologies, "newtonian and/or modified_hbp (dam break)")
        ->check(CLI::IsMember({"newtonian", "modified_hbp"}));
    bench->add_option("--steps", bo.steps, "Timed steps per dam-break record")->check(CLI::PositiveNumber);
    bench->add_option("--warmup", bo.warmup, "Untimed steps before them (the flowing phase)")->check(CLI::NonNegativeNumber);
    bench->add_option("--terrain-steps", bo.terrain_steps, "Timed steps of the terrain record")->check(CLI::PositiveNumber);
    bench->add_option("--terrain-warmup", bo.terrain_warmup_s, "Simulated time before them [s]")->check(CLI::NonNegativeNumber);
    auto* no_box_flag = bench->add_flag("--no-box", no_box, "Leave out the dam-break records");
    bench->add_flag("--no-terrain", no_terrain, "Leave out the terrain record")->excludes(no_box_flag);  // (both: nothing to time)
    bench->add_option("--json", json_path, "Write the records as JSON");
    bench->add_option("--write-cases", cases_dir, "Write the bench geometries as case files (and the terrain DEM) into DIR, then exit");
    bench->add_option("--record", record, "Run one record in this process (what bench does per record)")->group("");
    bench->add_option("--record-out", record_out, "Where --record writes its JSON")->group("");

    auto* check = app.add_subcommand("check", "Validate a case or matrix file without running: particle counts and memory");
    std::string check_path;
    std::vector<std::string> check_overrides;
    check->add_option("case", check_path, "Case file (TOML)")->required();
    check->add_option("--set", check_overrides, "Override a case value: table.key=value");
    check->add_option("--max-memory", max_memory, max_memory_help);

    auto* report = app.add_subcommand("report", "Write RUN_DIR/report/report.html (maps, hydrographs, forces) and its PNGs");
    std::string report_dir;
    report->add_option("run_dir", report_dir, "A run's output folder")->required()->check(CLI::ExistingDirectory);

    auto* matrix = app.add_subcommand("matrix", "Run a scenario matrix (dam layouts, sweeps), compare and rank the groups");
    std::string matrix_path, matrix_out, matrix_group, collect_dir;
    int jobs = 1, matrix_threads = 0;
    long parent_pid = 0;
    bool emit = false, matrix_quiet = false;
    std::vector<std::string> matrix_overrides;
    auto* matrix_file = matrix->add_option("matrix", matrix_path, "Matrix file (TOML)");
    auto* matrix_out_opt = matrix->add_option("--out", matrix_out, "Output folder (one sub-folder per group)");
    matrix->add_option("--jobs", jobs, "Groups run at a time (separate processes)")->check(CLI::Range(1, 4096));
    matrix->add_option("--threads", matrix_threads, "OpenMP threads per group (default: cores / jobs)")->check(CLI::Range(0, 4096));
    matrix->add_option("--set", matrix_overrides, "Override a scenario value in every group: table.key=value");
    matrix->add_option("--max-memory", max_memory, std::string(max_memory_help) + "; shared by the --jobs running at a time");
    auto* group_opt =
        matrix->add_option("--group", matrix_group, "Run only this group, in this process (what each job and cluster task does)");
    matrix->add_flag("--emit-slurm", emit, "Write OUT/slurm.sh, a job array with one group per task, instead of running")
        ->excludes(group_opt);
    matrix->add_option("--collect", collect_dir, "Build the comparison and report from the finished group folders in DIR")
        ->check(CLI::ExistingDirectory)
        ->excludes(matrix_file)
        ->excludes(matrix_out_opt);
    matrix->add_flag("--quiet", matrix_quiet, "No progress output");
    matrix->add_option("--parent-pid", parent_pid, "With --group: end (checkpointing) when this process ends")->group("");

    auto* models = app.add_subcommand("models", "List the laws and numerical choices a case file can name, with their parameters");

    auto* terrain = app.add_subcommand("terrain", "Terrain tools");
    terrain->require_subcommand(1);
    auto* synth = terrain->add_subcommand("synth", "Write a synthetic torrent-catchment DEM (GeoTIFF)");
    debrisflow::CatchmentParams cp;
    std::string synth_out;
    synth->add_option("--out", synth_out, "GeoTIFF to write")->required();
    synth->add_option("--cell", cp.cell, "Cell size [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--width", cp.width, "Valley width [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--upper-slope", cp.upper_slope_deg, "Upper channel slope [deg]")->capture_default_str()->check(CLI::Range(1.0, 59.0));
    synth->add_option("--middle-slope", cp.middle_slope_deg, "Middle reach slope [deg]")->capture_default_str()->check(CLI::Range(1.0, 59.0));
    synth->add_option("--fan-slope", cp.fan_slope_deg, "Fan slope [deg]")->capture_default_str()->check(CLI::Range(1.0, 59.0));
    synth->add_option("--crs", cp.crs, "CRS of the map coordinates")->capture_default_str();
    synth->add_option("--upper-length", cp.upper_length, "Upper channel length [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--middle-length", cp.middle_length, "Middle reach length [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--fan-length", cp.fan_length, "Fan length [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--village-length", cp.village_length, "Village area length [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--village-slope", cp.village_slope_deg, "Village area slope [deg]")->capture_default_str()->check(CLI::Range(1.0, 59.0));
    synth->add_option("--transition", cp.transition, "Length of the slope changes [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--channel-half-width", cp.channel_half_width, "Channel half-width [m]")->capture_default_str()->check(CLI::PositiveNumber);
    synth->add_option("--channel-depth", cp.channel_depth, "Channel incision [m]")->capture_default_str()->check(CLI::NonNegativeNumber);
    synth->add_option("--outlet-elevation", cp.outlet_elevation, "Elevation at the lower end [m]")->capture_default_str();
    synth->add_option("--x0", cp.x0, "Map x of the south-west corner [m]")->capture_default_str();
    synth->add_option("--y0", cp.y0, "Map y of the south-west corner [m]")->capture_default_str();

    if (argc > 1 && argv[1][0] != '-') {  // name an unknown subcommand (CLI11 says only "a subcommand is required")
        std::string known;
        bool found = false;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
            found = found || sub->get_name() == argv[1];
            known += (known.empty() ? "" : ", ") + sub->get_name();
        }
        if (!found) {
            std::cerr << "error: unknown subcommand '" << argv[1] << "' (expected one of " << known << "; see --help)\n";
            return debrisflow::exit_code::kUsage;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --version
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);  // prints the message
        return debrisflow::exit_code::kUsage;
    }
    double max_memory_bytes = 0;  // 0: the memory available
    if (!max_memory.empty()) {
        try {
            max_memory_bytes = debrisflow::parse_memory_size(max_memory, "--max-memory");
        } catch (const std::invalid_argument& e) {
            std::cerr << "error: " << e.what() << "\n";
            return debrisflow::exit_code::kUsage;
        }
    }
    if (*run || (*matrix && collect_dir.empty() && !emit)) catch_stop_signals();
    try {
        if (*run) {
            const auto c = debrisflow::load_case(case_path, overrides, nullptr, max_memory_bytes);
            debrisflow::check_out_dir_holds_no_input(c.input_files, out_dir, "--out");
            if (stopped_in_set_up(out_dir)) return debrisflow::exit_code::kInterrupted;
            prepare_out(out_dir);
            debrisflow::RunOptions ro;
            ro.out_dir = out_dir;
            ro.threads = threads;
            ro.progress = !quiet;
            ro.resume = resume;
            ro.stop = &g_stop;
            ro.program = program_text();
            const auto r = debrisflow::run_case(c, ro);
            if (r.interrupted) {
                std::cerr << r.error << "\n";
                return debrisflow::exit_code::kInterrupted;
            }
            if (!r.ok) {
                std::cerr << "error: " << r.error << "\n(last good state written to " << out_dir << ")\n";
                return debrisflow::exit_code::kRunFailed;
            }
        } else if (*check && is_matrix_file(check_path)) {
            const auto m = debrisflow::load_matrix(check_path, check_overrides, true, max_memory_bytes);  // loads every group's scenario
            std::cout << check_path << ": valid matrix '" << m.name << "' (" << m.kind << "), " << m.groups.size()
                      << " groups from " << m.base << ", baseline " << m.baseline << "\n";
            for (const auto& g : m.groups) {
                const auto c = debrisflow::group_case(m, g);
                const auto ps = debrisflow::build_particles(c);
                const std::size_t fluid = ps.count(debrisflow::Kind::Fluid);
                std::cout << "  " << g.name << " (" << g.label << "): " << fluid << " fluid + " << ps.size() - fluid
                          << " boundary particles\n";
            }
        } else if (*check) {
            const auto c = debrisflow::load_case(check_path, check_overrides, nullptr, max_memory_bytes);
            std::vector<std::string> warnings;
            const auto ps = debrisflow::build_particles(c, &warnings);
            const std::size_t fluid = ps.count(debrisflow::Kind::Fluid);
            std::cout << check_path << ": valid\n  " << fluid << " fluid + " << ps.size() - fluid
                      << " boundary particles at dp = " << c.solver.dp << " m, Cs = " << c.solver.sound_speed << " m/s\n";
            debrisflow::describe_scene(c, std::cout);
            for (const auto& w : warnings) std::cout << "  warning: " << w << "\n";
            const auto m = debrisflow::estimate_memory(c, fluid, ps.size() - fluid);
            std::cout << "  estimated memory: " << debrisflow::format_bytes(m.run_bytes) << " while running, "
                      << debrisflow::format_bytes(m.setup_peak_bytes) << " at the peak of the set-up (limit "
                      << debrisflow::format_bytes(debrisflow::memory_limit_or_available(max_memory_bytes)) << ")\n";
        } else if (*matrix) {
            if (!collect_dir.empty()) {
                std::vector<std::string> unfinished;  // not ranked: the exit code says so, as the matrix's own
                std::cout << debrisflow::collect_matrix(collect_dir, &unfinished) << "\n";
                if (unfinished.empty()) return 0;
                std::cerr << "groups not completed (not ranked):";
                for (const auto& g : unfinished) std::cerr << " " << g;
                std::cerr << "\n";
                return debrisflow::exit_code::kRunFailed;
            }
            if (matrix_path.empty() || matrix_out.empty()) {  // a usage error, as CLI11's own
                std::cerr << "error: matrix: give MATRIX.toml and --out DIR (or --collect DIR)\n";
                return debrisflow::exit_code::kUsage;
            }
            // the groups running at a time share the limit (a group process gets its share)
            const double group_memory = !matrix_group.empty() || (max_memory_bytes <= 0 && jobs == 1)
                                            ? max_memory_bytes
                                            : debrisflow::memory_limit_or_available(max_memory_bytes) / jobs;
            const auto m = debrisflow::load_matrix(matrix_path, matrix_overrides, matrix_group.empty(), group_memory);
            if (!matrix_group.empty()) debrisflow::find_group(m, matrix_group);  // throws if it has no such group
            // the matrix file and the scenarios' inputs stay out of the results' folder (a --group
            // child, which does not load every group, checks the matrix file only)
            debrisflow::check_out_dir_holds_no_input(m.input_files, matrix_out, "--out");
            if (stopped_in_set_up(matrix_out)) return debrisflow::exit_code::kInterrupted;
            prepare_out(matrix_out);  // after the matrix and the group are valid: a refused one leaves no folder (as `run`)
            const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
            if (emit) {
                std::cout << debrisflow::emit_slurm(m, matrix_out, exe, matrix_threads) << "\n";
                return 0;
            }
            if (!matrix_group.empty()) {
                // a group started by a matrix process ends with it: SIGTERM (a checkpoint and exit
                // 130, resumable) when the parent ends, however it ends (kill -9 included)
                if (parent_pid > 0) {
                    prctl(PR_SET_PDEATHSIG, SIGTERM);
                    if (getppid() != static_cast<pid_t>(parent_pid)) return debrisflow::exit_code::kInterrupted;  // already gone
                }
                const auto r = debrisflow::run_group(m, matrix_group, matrix_out, matrix_threads, &g_stop, !matrix_quiet, program_text());
                if (r.interrupted) return debrisflow::exit_code::kInterrupted;
                if (!r.ok) {
                    std::cerr << "error: " << r.error << "\n";
                    return debrisflow::exit_code::kRunFailed;
                }
                return 0;
            }
            if (!matrix_quiet) std::cerr << m.name << ": " << m.groups.size() << " groups from " << m.base << "\n";
            debrisflow::MatrixRunOptions mo;
            mo.out_dir = matrix_out;
            mo.jobs = jobs;
            mo.threads = matrix_threads;
            mo.executable = exe;
            mo.progress = !matrix_quiet;
            mo.stop = &g_stop;
            return debrisflow::run_matrix(m, mo);
        } else if (*models) {
            print_models(std::cout);
        } else if (*report) {
            // not while a run writes the folder (its summary is the last run's, its series half
            // written): the run's own lock, held for the report's writing
            std::optional<debrisflow::FolderLock> lock;  // (a folder without a summary is refused by the report, unlocked)
            if (std::filesystem::exists(std::filesystem::path(report_dir) / debrisflow::kSummaryFile))
                lock.emplace(report_dir, debrisflow::kRunLockFile, "the run folder");
            std::cout << debrisflow::write_run_report(report_dir) << "\n";
        } else if (*synth) {
            const std::string ext = std::filesystem::path(synth_out).extension().string();
            if (ext != ".tif" && ext != ".tiff" && ext != ".TIF" && ext != ".TIFF")  // (it wrote a GeoTIFF under any name)
                throw std::runtime_error("--out " + synth_out + ": terrain synth writes a GeoTIFF; give a .tif file name");
            debrisflow::write_geotiff(synth_out, debrisflow::synthetic_catchment(cp), "elevation [m]");
            std::cout << synth_out << "\n";
        } else if (*bench) {
            if (!cases_dir.empty()) {
                for (const auto& f : debrisflow::write_bench_cases(cases_dir)) std::cout << f << "\n";
                return debrisflow::exit_code::kOk;
            }
            if (!record.empty()) {  // a child of run_bench
                const auto r = debrisflow::run_bench_record(record, bo.dps.at(0), bo.rheologies.at(0), bo);
                debrisflow::write_file_atomic(record_out, debrisflow::bench_record_json(r) + "\n");
                return debrisflow::exit_code::kOk;
            }
            bo.box = !no_box;
            bo.terrain = !no_terrain;
            bo.executable = std::filesystem::read_symlink("/proc/self/exe").string();
            const auto recs = debrisflow::run_bench(bo);
            if (!json_path.empty()) {
                nlohmann::json j = nlohmann::json::array();
                for (const auto& r : recs) j.push_back(nlohmann::json::parse(debrisflow::bench_record_json(r)));
                debrisflow::write_file_atomic(json_path, j.dump(2) + "\n");
            }
        }
    } catch (const debrisflow::WriteError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return debrisflow::exit_code::kWriteFailed;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return debrisflow::exit_code::kError;
    }
    return debrisflow::exit_code::kOk;
}
