#include "debrisflow/scenarios/matrix_run.hpp"

#include "debrisflow/scenarios/folder_lock.hpp"

#include "debrisflow/scenarios/exit_codes.hpp"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/report.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/terrain/raster_io.hpp"

extern char** environ;

namespace debrisflow {

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json_file(const fs::path& p) {
    std::ifstream in(p);
    if (!in) return nlohmann::json();
    try {
        return nlohmann::json::parse(in);
    } catch (const std::exception&) {
        return nlohmann::json();
    }
}

std::string shell_quote(const std::string& s) {
    std::string o = "'";
    for (char ch : s) o += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return o + "'";
}

}  // namespace

namespace {
// The summary of a group folder; status "missing" when there is none (or it cannot be read).
RunSummary group_summary(const fs::path& dir) {
    try {
        return read_run_summary((dir / kSummaryFile).string());
    } catch (const std::runtime_error&) {
        RunSummary s;
        s.status = "missing";
        return s;
    }
}
}  // namespace

std::string group_status(const std::string& dir) {
    const RunSummary s = group_summary(dir);
    if (s.status != "missing") return s.status;
    return fs::exists(fs::path(dir) / kCheckpointFile) ? "interrupted" : "pending";
}

RunResult run_group(const MatrixDefinition& m, const std::string& group, const std::string& out_dir, int threads,
                    const std::atomic<bool>* stop, bool progress, const std::string& program) {
    const CaseDefinition c = group_case(m, find_group(m, group));
    const fs::path dir = fs::path(out_dir) / group;
    fs::create_directories(dir);
    RunOptions o;
    o.out_dir = dir.string();
    o.threads = threads;
    o.progress = progress;
    o.resume = fs::exists(dir / kCheckpointFile);
    o.stop = stop;
    o.progress_file = (dir / kProgressFile).string();
    o.checkpoint_wall_s = 60.0;
    o.program = program;
    return run_case(c, o);
}

void write_matrix_manifest(const MatrixDefinition& m, const std::string& out_dir) {
    nlohmann::json groups = nlohmann::json::array();
    for (const auto& g : m.groups)
        groups.push_back({{"name", g.name}, {"label", g.label}, {"structures", g.structures}, {"set", g.overrides}, {"inputs", g.inputs}});
    nlohmann::json rank = nlohmann::json::array();
    for (const auto& r : m.rank) rank.push_back((r.descending ? "-" : "") + r.column);
    const nlohmann::json j{{"matrix_file", fs::absolute(m.source).string()},
                           {"name", m.name},
                           {"base", fs::absolute(m.base).string()},
                           {"kind", m.kind},
                           {"optional", m.optional},
                           {"baseline", m.baseline},
                           {"rank_by", rank},
                           {"set", m.overrides},
                           {"groups", groups}};
    fs::create_directories(out_dir);
    write_file_atomic((fs::path(out_dir) / "matrix.json").string(), j.dump(2) + "\n");
}

namespace {
void read_manifest_fields(const nlohmann::json& j, MatrixDefinition& m);
}

MatrixDefinition read_matrix_manifest(const std::string& out_dir) {
    const fs::path p = fs::path(out_dir) / "matrix.json";
    const nlohmann::json j = read_json_file(p);
    if (!j.is_object()) throw CaseError(p.string() + ": missing or unreadable (is " + out_dir + " a matrix output folder?)");
    MatrixDefinition m;
    try {
        read_manifest_fields(j, m);
    } catch (const nlohmann::json::exception& e) {  // (the library's message named neither file nor key)
        throw CaseError(p.string() + ": not a matrix folder's manifest this program can read (" + e.what() +
                        "; written by `debrisflow matrix`, edited or from another version?): run the matrix again into this folder");
    }
    return m;
}

namespace {
// matrix.json's fields (nlohmann's exceptions on a missing key or another type)
void read_manifest_fields(const nlohmann::json& j, MatrixDefinition& m) {
    m.source = j.at("matrix_file");
    m.name = j.at("name");
    m.base = j.at("base");
    m.kind = j.at("kind");
    m.optional = j.at("optional").get<std::vector<std::string>>();
    m.baseline = j.at("baseline");
    m.overrides = j.at("set").get<std::vector<std::string>>();
    for (const auto& r : j.at("rank_by")) {
        const std::string s = r;
        if (s.empty()) throw nlohmann::json::other_error::create(501, "an empty rank_by column", &r);
        m.rank.push_back({s[0] == '-' ? s.substr(1) : s, s[0] == '-'});
    }
    for (const auto& g : j.at("groups"))
        m.groups.push_back({g.at("name"), g.at("structures").get<std::vector<std::string>>(), g.at("set").get<std::vector<std::string>>(),
                            g.at("label"), g.value("inputs", std::string())});  // (folders of before 2026-12-25: none)
}
}  // namespace

std::optional<double> matrix_eta(const std::vector<GroupPace>& running, std::size_t waiting,
                                 const std::vector<double>& finished_wall_s, int jobs) {
    double per_group = 0;
    if (!finished_wall_s.empty()) {
        for (double w : finished_wall_s) per_group += w;
        per_group /= static_cast<double>(finished_wall_s.size());
    } else if (!running.empty()) {
        for (const GroupPace& g : running) per_group += g.elapsed_s + g.eta_s;
        per_group /= static_cast<double>(running.size());
    } else {
        return std::nullopt;
    }
    double work = static_cast<double>(waiting) * per_group, longest = 0;
    for (const GroupPace& g : running) {
        work += g.eta_s;
        longest = std::max(longest, g.eta_s);
    }
    return std::max(longest, work / static_cast<double>(std::max(1, jobs)));
}

int run_matrix(const MatrixDefinition& m, const MatrixRunOptions& o) {
    const FolderLock lock(o.out_dir, kMatrixLockFile, "the matrix folder");  // one matrix process per folder
    write_matrix_manifest(m, o.out_dir);
    const int jobs = std::max(1, o.jobs);
    const int threads = o.threads > 0 ? o.threads
                                      : std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / jobs);
    std::vector<std::string> todo;
    for (const auto& g : m.groups) {
        const fs::path dir = fs::path(o.out_dir) / g.name;
        const std::string st = group_status(dir.string());
        if (st == "completed") {
            // a completed group counts only if it ran on the inputs the matrix gives it now (the
            // base case, the matrix's and the group's set, the files they read); summaries
            // written before 2026-12-25 carry no fingerprint and count as before
            const std::string ran = group_summary(dir).inputs;
            if (!ran.empty() && ran != (g.inputs.empty() ? group_case(m, g).inputs_fingerprint : g.inputs))
                throw CaseError(m.source + ": group '" + g.name + "' in " + dir.string() +
                                " was run on other inputs than the matrix gives it now (the base case " + m.base +
                                ", the matrix's or the group's set, or a file they read changed since): its results "
                                "would be compared as if they were this scenario's; run the matrix into another --out "
                                "folder, or remove " + dir.string() + " to run the group again");
            if (o.progress) std::cerr << "  " << g.name << " (" << g.label << "): already completed\n";
            continue;
        }
        todo.push_back(g.name);
    }
    std::signal(SIGCHLD, SIG_DFL);  // an inherited SIG_IGN would reap the children behind our back
    std::map<pid_t, std::string> running;
    // on any error below, the running groups are asked to checkpoint and are waited for
    struct StopChildren {
        std::map<pid_t, std::string>& running;
        ~StopChildren() {
            for (const auto& [pid, g] : running) kill(pid, SIGINT);
            for (const auto& [pid, g] : running) waitpid(pid, nullptr, 0);
        }
    } guard{running};
    std::vector<std::string> failed;
    std::map<std::string, double> started;  // group -> elapsed() at its start
    std::vector<double> finished_wall;       // wall times of the groups completed in this run
    std::size_t next = 0, done = m.groups.size() - todo.size();
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    double last_report = -10.0;
    bool stopping = false;
    while ((!stopping && next < todo.size()) || !running.empty()) {
        if (o.stop && o.stop->load() && !stopping) {
            stopping = true;
            for (const auto& [pid, g] : running) kill(pid, SIGINT);  // each child checkpoints and exits
            if (o.progress) std::cerr << "stopping: the running groups write a checkpoint\n";
        }
        while (!stopping && next < todo.size() && static_cast<int>(running.size()) < jobs) {
            const std::string g = todo[next++];
            const fs::path dir = fs::path(o.out_dir) / g;
            fs::create_directories(dir);
            // --parent-pid: the child ends (checkpointing) when this process ends, however it ends
            std::vector<std::string> args{o.executable, "matrix", m.source, "--out", o.out_dir, "--group", g,
                                          "--threads", std::to_string(threads), "--parent-pid", std::to_string(getpid())};
            for (const auto& s : m.overrides) {
                args.push_back("--set");
                args.push_back(s);
            }
            if (m.max_memory_bytes > 0) {
                args.push_back("--max-memory");
                args.push_back(std::to_string(static_cast<long long>(m.max_memory_bytes)));
            }
            std::vector<char*> argv;
            for (auto& a : args) argv.push_back(a.data());
            argv.push_back(nullptr);
            posix_spawn_file_actions_t fa;
            posix_spawn_file_actions_init(&fa);
            const std::string log = (dir / "run.log").string();
            posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
            posix_spawn_file_actions_adddup2(&fa, 1, 2);
            // own process group: a Ctrl-C at the terminal reaches only this process, which asks
            // each child once to checkpoint and stop (a second signal would kill it outright)
            posix_spawnattr_t attr;
            posix_spawnattr_init(&attr);
            posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
            posix_spawnattr_setpgroup(&attr, 0);
            pid_t pid = 0;
            const int rc = posix_spawn(&pid, o.executable.c_str(), &fa, &attr, argv.data(), environ);
            posix_spawn_file_actions_destroy(&fa);
            posix_spawnattr_destroy(&attr);
            if (rc != 0) throw std::runtime_error("cannot start " + o.executable + " for group " + g);
            running[pid] = g;
            started[g] = elapsed();
            if (o.progress) std::cerr << "  " << g << ": started (log " << log << ")\n";
        }
        int status = 0;
        const pid_t pid = waitpid(-1, &status, WNOHANG);
        if (pid < 0 && errno == ECHILD && !running.empty()) {  // reaped elsewhere: judge by the folders
            for (const auto& [p, g] : running) {
                const std::string st = group_status((fs::path(o.out_dir) / g).string());
                if (st == "completed") ++done;
                else failed.push_back(g);
            }
            running.clear();
            continue;
        }
        if (pid > 0 && running.count(pid)) {
            const std::string g = running[pid];
            running.erase(pid);
            const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            const std::string st = group_status((fs::path(o.out_dir) / g).string());
            if (st == "completed") {
                ++done;
                finished_wall.push_back(elapsed() - started[g]);
            } else if (!stopping || code != 130) {
                failed.push_back(g);
            }
            if (o.progress)
                std::cerr << "  " << g << ": " << st << (st == "completed" ? "" : " (exit " + std::to_string(code) + ", see " + g + "/run.log)")
                          << "  [" << done << "/" << m.groups.size() << " groups done]\n";
            continue;
        }
        if (o.progress && elapsed() - last_report > 10.0) {
            last_report = elapsed();
            std::ostringstream line;
            line << std::fixed << std::setprecision(1) << "  [" << done << "/" << m.groups.size() << " done, "
                 << running.size() << " running, " << todo.size() - next << " waiting]";
            std::vector<GroupPace> paces;
            bool at_most = false;  // a group that ends once at rest may end well before its end_time
            for (const auto& [p, g] : running) {
                const nlohmann::json pr = read_json_file(fs::path(o.out_dir) / g / kProgressFile);
                if (!pr.is_object()) continue;
                const bool stops = pr.value("stops_at_rest", false);
                at_most = at_most || stops;
                line << " " << g << ": t = " << pr["time_s"].get<double>() << "/" << pr["end_time_s"].get<double>()
                     << " s, ETA " << (stops ? "<= " : "") << std::setprecision(0) << pr["eta_s"].get<double>() << " s"
                     << std::setprecision(1);
                paces.push_back({elapsed() - started[g], pr["eta_s"].get<double>()});
            }
            // overall: what the running groups say they need, and the waiting ones at a group's pace
            if (const auto eta = matrix_eta(paces, todo.size() - next, finished_wall, jobs))
                line << "; overall ETA " << std::setprecision(0) << *eta << " s" << (at_most ? " (less where groups stop at rest)" : "");
            std::cerr << line.str() << "\n";
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (stopping) {
        std::cerr << "matrix stopped: " << done << " of " << m.groups.size()
                  << " groups completed; run the same command again to continue\n";
        return exit_code::kInterrupted;
    }
    const std::string report = collect_matrix(o.out_dir);
    if (o.progress) std::cerr << "comparison: " << (fs::path(o.out_dir) / "comparison.csv").string() << "\n";
    std::cout << report << "\n";
    if (!failed.empty()) {
        std::cerr << "failed groups:";
        for (const auto& g : failed) std::cerr << " " << g;
        std::cerr << "\n";
        return exit_code::kRunFailed;
    }
    return exit_code::kOk;
}

namespace {

// A sweep whose groups differ in dp (a resolution study, docs/verification.md "Convergence
// with dp"): convergence.csv, and a line naming the figures whose two finest runs lie more than
// 10% (and more than the figure's resolution) apart.
std::optional<Convergence> write_resolution_study(const std::string& out_dir, const MatrixDefinition& m,
                                                  const std::vector<RunSummary>& sums, const Comparison& cmp) {
    if (m.kind != "sweep" || sums.size() < 2) return std::nullopt;
    std::vector<double> dp, h, interval;
    for (const auto& s : sums) {
        if (s.status != "completed") return std::nullopt;
        dp.push_back(s.dp_m);
        h.push_back(s.smoothing_length_m);
        interval.push_back(s.monitor_interval_s.value_or(0.0));
    }
    std::optional<Convergence> study = convergence_study(cmp, dp, h, interval);
    if (!study) return std::nullopt;  // not a sweep over dp
    const fs::path file = fs::path(out_dir) / "convergence.csv";
    write_file_atomic(file.string(), convergence_csv(*study));
    std::ostringstream line;
    line << "resolution study (" << file.string() << "): " << study->headline();
    const std::vector<std::string> off = study->not_converged();
    if (!off.empty()) {
        line << "; not converged:";
        for (const auto& c : off) line << " " << c;
    }
    std::cerr << line.str() << "\n";
    return study;
}

}  // namespace

std::string collect_matrix(const std::string& out_dir, std::vector<std::string>* unfinished) {
    const MatrixDefinition m = read_matrix_manifest(out_dir);
    std::vector<RunSummary> sums;
    for (const auto& g : m.groups) {
        sums.push_back(group_summary(fs::path(out_dir) / g.name));
        // the folder holds the group's own run: that of the inputs the matrix gave it (a run of
        // another case copied in was ranked as the group)
        const std::string& ran = sums.back().inputs;
        if (sums.back().status == "completed" && !g.inputs.empty() && !ran.empty() && ran != g.inputs)
            throw CaseError((fs::path(out_dir) / g.name / kSummaryFile).string() + ": group '" + g.name +
                            "' holds a run of other inputs than the matrix gave it (" + m.source +
                            "; another case, or its files changed since): run the matrix again, with --group " + g.name +
                            " into a fresh folder, or remove " + (fs::path(out_dir) / g.name).string());
    }
    if (unfinished)
        for (std::size_t k = 0; k < m.groups.size(); ++k)
            if (sums[k].status != "completed") unfinished->push_back(m.groups[k].name + " (" + sums[k].status + ")");
    const Comparison cmp = compare_groups(m, sums);
    write_file_atomic((fs::path(out_dir) / "comparison.json").string(), nlohmann::json(cmp).dump(2) + "\n");
    write_file_atomic((fs::path(out_dir) / "comparison.csv").string(), comparison_csv(cmp));
    const std::optional<Convergence> study = write_resolution_study(out_dir, m, sums, cmp);
    // difference maps against the baseline, made anew: those of an earlier collection (a group
    // since failed or left out of the matrix, or a baseline since gone) go first
    std::error_code ec;
    if (fs::is_directory(fs::path(out_dir) / "differences", ec))
        for (const auto& e : fs::directory_iterator(fs::path(out_dir) / "differences", ec))
            if (e.path().extension() == ".tif" && e.path().filename().string().find("_minus_") != std::string::npos)
                fs::remove(e.path(), ec);
    for (const char* field : {"deposit_depth", "max_depth"}) {
        const fs::path bp = fs::path(out_dir) / m.baseline / map_file_path(field);
        const auto base = std::find_if(m.groups.begin(), m.groups.end(), [&](const auto& g) { return g.name == m.baseline; });
        if (!fs::exists(bp) || base == m.groups.end() || sums[static_cast<std::size_t>(base - m.groups.begin())].status != "completed")
            continue;
        const Raster b = read_dem(bp.string());
        for (std::size_t gi = 0; gi < m.groups.size(); ++gi) {
            const auto& g = m.groups[gi];
            if (g.name == m.baseline || sums[gi].status != "completed") continue;  // a failed group has no result map
            const fs::path gp = fs::path(out_dir) / g.name / map_file_path(field);
            if (!fs::exists(gp)) continue;
            Raster r = read_dem(gp.string());
            if (r.nx != b.nx || r.ny != b.ny || std::abs(r.x0 - b.x0) > 1e-6 || std::abs(r.y0 - b.y0) > 1e-6) {
                std::cerr << "warning: " << gp.string() << " is not on the baseline's grid; no difference map\n";
                continue;
            }
            for (std::size_t k = 0; k < r.z.size(); ++k) r.z[k] -= b.z[k];
            fs::create_directories(fs::path(out_dir) / "differences");
            write_geotiff((fs::path(out_dir) / "differences" / (g.name + "_minus_" + m.baseline + "_" + field + ".tif")).string(),
                          r, std::string(field) + " of " + g.name + " minus " + m.baseline + " [m]");
        }
    }
    return write_matrix_report(out_dir, cmp, study ? &*study : nullptr);
}

std::string emit_slurm(const MatrixDefinition& m, const std::string& out_dir, const std::string& exe, int threads) {
    write_matrix_manifest(m, out_dir);
    const int t = threads > 0 ? threads : 8;
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << "# One debrisflow matrix group per array task; the folders are resumable: resubmit to\n"
      << "# continue interrupted groups (finished ones are skipped). When every task is done:\n"
      << "#   " << exe << " matrix --collect " << shell_quote(fs::absolute(out_dir).string()) << "\n"
      << "#SBATCH --job-name=" << m.name << "\n"
      << "#SBATCH --array=0-" << m.groups.size() - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << t << "\n"
      << "#SBATCH --output=" << fs::absolute(out_dir).string() << "/slurm-%A_%a.log\n"
      << "set -euo pipefail\nGROUPS_=(";
    for (const auto& g : m.groups) s << " " << g.name;
    s << " )\nexport OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-" << t << "}\n"
      << "exec " << shell_quote(exe) << " matrix " << shell_quote(fs::absolute(m.source).string()) << " --out "
      << shell_quote(fs::absolute(out_dir).string()) << " --group \"${GROUPS_[$SLURM_ARRAY_TASK_ID]}\" --threads \"$OMP_NUM_THREADS\"";
    for (const auto& o : m.overrides) s << " --set " << shell_quote(o);
    if (m.max_memory_bytes > 0) s << " --max-memory " << static_cast<long long>(m.max_memory_bytes);
    s << "\n";
    const std::string path = (fs::path(out_dir) / "slurm.sh").string();
    write_file_atomic(path, s.str());
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
    return path;
}

}  // namespace debrisflow
