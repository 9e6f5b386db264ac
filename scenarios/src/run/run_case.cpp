#include "debrisflow/scenarios/run_case.hpp"

#include "debrisflow/reporting/design_loads.hpp"

#include "debrisflow/scenarios/folder_lock.hpp"

#include <optional>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <type_traits>

#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include "debrisflow/core/parallel.hpp"
#include "debrisflow/scenarios/checkpoint.hpp"
#include "debrisflow/scenarios/fluid_sources.hpp"
#include "debrisflow/scenarios/run_watch.hpp"
#include "debrisflow/reporting/monitors.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/snapshots.hpp"
#include "debrisflow/terrain/qgis_style.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/vector_io.hpp"

namespace debrisflow {

namespace fs = std::filesystem;

namespace {

std::string snapshot_name(int k) {
    std::ostringstream s;
    s << kSnapshotDir << "/particles_" << std::setw(5) << std::setfill('0') << k << ".vtp";
    return s.str();
}

// The scene of a terrain case for the summary.
TerrainSummary terrain_summary(const TerrainScene& t) {
    TerrainSummary s;
    s.dem = fs::absolute(t.dem_path).lexically_normal().string();  // (the folder's files name it wherever they are read)
    s.crs = crs_label(t.dem.crs_wkt);
    s.origin_m = {t.columns.frame.ox, t.columns.frame.oy, t.columns.frame.oz};
    s.columns = t.columns.active_columns();
    s.terrain_particles = t.terrain.particles;
    s.terrain_layers = {t.terrain.min_layers, t.terrain.max_layers};
    s.release = {t.plan.particles, t.plan.area_m2, t.plan.depth_m, t.plan.requested_volume_m3,
                 t.plan.realised_volume_m3, t.plan.max_height_m};
    for (const auto& b : t.built) {
        BuiltSummary e;
        e.name = b.name;
        e.type = b.type;
        if (b.body >= 0) {
            e.body = b.body;
            e.particles = b.particles;
            e.crest_elevation_m = b.crest_elevation;
            e.thickness_m = b.thickness_m;
        }
        if (b.type == "check_dam") {
            e.face_area_m2 = b.face_area_m2;
            e.downstream_normal = b.downstream;
        } else {
            e.target_elevation_m = b.target_elevation;
            e.cut_m3 = b.cut_m3;
            e.fill_m3 = b.fill_m3;
        }
        s.structures.push_back(e);
    }
    s.warnings = t.warnings;
    return s;
}

// Each structure's name and plan-view footprint (terrain cases; none in box cases).
std::vector<std::pair<std::string, Polygon>> structure_footprints(const CaseDefinition& c) {
    std::vector<std::pair<std::string, Polygon>> fp;
    if (c.terrain)
        for (const auto& b : c.terrain->built) fp.emplace_back(b.name, b.footprint);
    return fp;
}

// The fluid particles of a set (their order kept).
ParticleSet fluid_of(const ParticleSet& ps) {
    std::vector<std::uint32_t> keep;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) keep.push_back(static_cast<std::uint32_t>(i));
    ParticleSet f = ps;
    f.permute(keep);
    return f;
}

// The boundary particles of `built` followed by the particles of `fluid` (a checkpoint's).
ParticleSet with_fluid_of(ParticleSet built, const ParticleSet& fluid) {
    std::vector<std::uint32_t> keep;
    for (std::size_t i = 0; i < built.size(); ++i)
        if (built.kind[i] == Kind::Boundary) keep.push_back(static_cast<std::uint32_t>(i));
    built.permute(keep);
    for (const auto& e : fluid.extra)
        if (!built.field(e.name)) built.add_field(e.name, e.unit);
    const std::size_t nb = built.size(), n = nb + fluid.size();
    built.for_each_field([&](const FieldInfo& f, auto& a) {
        using A = std::decay_t<decltype(a)>;
        const A* src = nullptr;
        fluid.for_each_field([&](const FieldInfo& g, const auto& b) {
            if constexpr (std::is_same_v<std::decay_t<decltype(b)>, A>)
                if (std::string(g.name) == f.name) src = &b;
        });
        a.resize(n);
        if (src)
            for (std::size_t k = 0; k < src->size() && nb + k < n; ++k) a[nb + k] = (*src)[k];
    });
    return built;
}

}  // namespace

void describe_scene(const CaseDefinition& c, std::ostream& out) {
    if (!c.terrain) return;
    const TerrainScene& t = *c.terrain;
    out << "  terrain: " << t.dem_path << " in " << crs_label(t.dem.crs_wkt) << ", " << t.columns.active_columns()
        << " columns, " << t.terrain.particles << " terrain particles (" << t.terrain.min_layers << "-"
        << t.terrain.max_layers << " layers)\n";
    if (t.release.area.empty() && !t.release.depth_raster)
        out << "  release: none at the start (the inflows and surges bring the debris)\n";
    else
        out << "  release: " << t.plan.particles << " particles, requested " << t.plan.requested_volume_m3
            << " m3, realised " << t.plan.realised_volume_m3 << " m3 (N dp^3)\n";
    for (const Inflow& in : t.inflows)
        out << "  inflow '" << in.name << "': " << in.volume() << " m3 over " << in.hydrograph.back()[0] << " s (peak "
            << in.peak() << " m3/s) at " << in.velocity_ms << " m/s through a band of " << in.slots.size() << " places\n";
    for (const Surge& sg : t.surges)
        out << "  surge '" << sg.name << "' at t = " << sg.start_s << " s: " << sg.plan.particles << " particles, requested "
            << sg.plan.requested_volume_m3 << " m3, realised " << sg.plan.realised_volume_m3 << " m3\n";
    for (const auto& b : t.built)
        out << "  " << b.type << " '" << b.name << "': "
            << (b.body >= 0 ? std::to_string(b.particles) + " particles" : std::string("terrain edit"))
            << (b.type == "check_dam" ? ", crest " + std::to_string(b.crest_elevation) + " m, face " +
                                            std::to_string(b.face_area_m2) + " m2"
                                      : "")
            << "\n";
    for (const auto& w : t.warnings) out << "  warning: " << w << "\n";
}

namespace {
// A new run (not a resume) into a folder that holds an earlier run's results: those files go
// first, so that the folder holds this run's only (the report read an earlier run's section and
// structure series, and an interrupted new run left the earlier run's maps beside its own
// summary). Only the files a run and `report` write, by name; anything else in the folder stays.
void remove_earlier_results(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const char* f : {kSummaryFile, kTimeSeriesFile, kCheckpointFile, kHdf5File, kTerrainEditedFile, kStructuresFile,
                          kSnapshotCollection, kResultsGeoPackage, kInundationPolygons, kInundationGeoPackage, kStaticSnapshot,
                          kSurfaceSnapshot})
        files.push_back(dir / f);
    for (const char* series : {"sections", "structures", "front", "balance"}) files.push_back(dir / series_file(series));
    for (const MapFile& m : map_files()) files.push_back(dir / map_file_path(m.name));
    std::vector<fs::path> styled = files;  // every GIS file's QGIS style beside it
    for (const fs::path& f : styled) files.push_back(fs::path(f).replace_extension(".qml"));
    std::error_code ec;
    auto ours = [&](const fs::path& sub, const std::string& prefix, const std::string& ext) {
        if (!fs::is_directory(dir / sub, ec)) return;
        for (const auto& e : fs::directory_iterator(dir / sub, ec)) {
            const std::string n = e.path().filename().string();
            if (e.is_regular_file(ec) && n.rfind(prefix, 0) == 0 && e.path().extension() == ext) files.push_back(e.path());
        }
    };
    ours(kSnapshotDir, "particles_", ".vtp");
    if (fs::exists(dir / "report" / "report.html", ec)) {  // the folder is `report`'s: its figures go with it
        ours("report", "", ".png");
        files.push_back(dir / "report" / "report.html");
    }
    for (const fs::path& f : files) fs::remove(f, ec);
    for (const char* sub : {"maps", kSnapshotDir, "report"})
        if (fs::is_directory(dir / sub, ec) && fs::is_empty(dir / sub, ec)) fs::remove(dir / sub, ec);
}
}  // namespace

RunResult run_case(const CaseDefinition& c, const RunOptions& opt) {
    const FolderLock lock(opt.out_dir, kRunLockFile, "the run folder");  // one writer at a time
    set_thread_count(opt.threads);
    const auto names = c.body_names();
    const std::string checkpoint_path = (fs::path(opt.out_dir) / kCheckpointFile).string();
    const std::string csv_path = (fs::path(opt.out_dir) / kTimeSeriesFile).string();
    const bool resuming = opt.resume && fs::exists(checkpoint_path);
    Checkpoint start;
    std::vector<std::string> scene;           // scene_fingerprint() of the case as built
    std::vector<std::string> build_warnings;  // fluid left out of box cases
    std::vector<std::string> run_warnings;    // found during the run (a surge on debris)
    if (resuming) {
        // the boundary as built from the case, the fluid as it was at the checkpoint
        start = read_checkpoint(checkpoint_path);
        // the model must be the one the checkpoint ran with: a resume with other physics would
        // splice two models into one result
        const std::vector<std::string> now = physics_fingerprint(c.solver);
        std::vector<std::string> stored_model;
        for (const auto& l : start.physics)
            if (l.rfind(kSceneLine, 0) != 0) stored_model.push_back(l);
        std::string changed;
        for (std::size_t k = 0; k < std::max(now.size(), stored_model.size()); ++k) {
            const std::string a = k < stored_model.size() ? stored_model[k] : "(none)", b = k < now.size() ? now[k] : "(none)";
            if (a != b) changed += (changed.empty() ? "" : "; ") + a + " -> " + b;
        }
        if (!changed.empty())
            throw std::runtime_error(checkpoint_path + ": the case's model changed since this checkpoint was written (" + changed +
                                     "): a resumed run would mix two models; restore the case, or run without --resume to start again");
        ParticleSet built = build_particles(c, &build_warnings);
        scene = scene_fingerprint(built, names);
        // the terrain, the structures and the release must be those the checkpoint ran on: its
        // fluid on another terrain would be a result of neither
        const std::string moved = scene_changes(start.physics, scene);
        if (!moved.empty())
            throw std::runtime_error(checkpoint_path + ": the case's scene changed since this checkpoint was written (" + moved +
                                     "): the DEM, the area of interest, a structure or the release differs; restore the case, "
                                     "or run without --resume to start again");
        start.particles = with_fluid_of(std::move(built), start.particles);
    } else {
        start.particles = build_particles(c, &build_warnings);
        scene = scene_fingerprint(start.particles, names);
    }
    RunResult res;
    res.fluid_particles = resuming ? start.initial_fluid : start.particles.count(Kind::Fluid);
    res.boundary_particles = start.particles.count(Kind::Boundary);
    res.mass_start = start.outflow_mass;  // on resume: what had already left counts too
    for (std::size_t i = 0; i < start.particles.size(); ++i)
        if (start.particles.kind[i] == Kind::Fluid) res.mass_start += start.particles.mass[i];
    if (opt.progress) {
        std::cerr << c.name << ": " << res.fluid_particles << " fluid + " << res.boundary_particles
                  << " boundary particles, dp = " << c.solver.dp << " m, Cs = " << c.solver.sound_speed << " m/s\n";
        describe_scene(c, std::cerr);
        for (const auto& w : build_warnings) std::cerr << "  warning: " << w << "\n";
        if (resuming) std::cerr << "  resuming from " << checkpoint_path << " at t = " << start.time << " s\n";
        if (resuming && start.time >= c.output.end_time)
            std::cerr << "  note: the checkpoint is at t = " << start.time << " s, at or past output.end_time = " << c.output.end_time
                      << " s: nothing is run and the results are the run's to " << start.time
                      << " s (a later end_time extends it)\n";
        else if (!resuming && opt.resume) std::cerr << "  no checkpoint in " << opt.out_dir << " to resume from: the run starts at t = 0\n";
    }
    RunMonitors monitors(c.monitor_context(), start.particles);  // the faces of the bodies from every particle
    Solver solver(c.solver, std::move(start.particles), static_cast<int>(names.size()));
    solver.set_clock(start.time, start.steps, start.last_dt);
    solver.set_outflow_mass(start.outflow_mass);
    // the case is accepted: an earlier run's results in the folder go (not before: a case refused
    // leaves the folder as it was)
    if (!resuming) remove_earlier_results(opt.out_dir);
    fs::create_directories(fs::path(opt.out_dir) / kSnapshotDir);
    if (c.terrain && !resuming) {  // the edited terrain and the structures, for QGIS (once the solver has
        // accepted the case: a case it refuses leaves no file behind)
        write_geotiff((fs::path(opt.out_dir) / kTerrainEditedFile).string(), c.terrain->edited, "edited terrain elevation [m]");
        auto fp = structure_footprints(c);
        for (const auto& p : c.terrain->release.footprint) fp.emplace_back("release", p);
        write_polygons((fs::path(opt.out_dir) / kStructuresFile).string(), fp, c.terrain->dem.crs_wkt, "structures");
        // their QGIS styles beside them
        write_file_atomic(qml_path((fs::path(opt.out_dir) / kTerrainEditedFile).string()),
                          raster_qml(c.terrain->edited, MapStyle{"edited terrain elevation [m]", "m", {}}));
        write_file_atomic(qml_path((fs::path(opt.out_dir) / kStructuresFile).string()), polygon_qml({120, 120, 120}, 0.6));
    }
    if (resuming) {
        try {
            solver.boundary().apply_densities(start.boundary_density);
            solver.set_boundary_selection(start.boundary_selection);
        } catch (const std::runtime_error& e) {
            throw std::runtime_error(checkpoint_path + ": " + e.what() + " (the case changed since the checkpoint?)");
        }
        try {
            monitors.load(start.monitors);
        } catch (const std::runtime_error& e) {
            throw std::runtime_error(checkpoint_path + ": " + e.what());
        }
    }

    RunWatch watch(c.output.rest, c.solver.sound_speed);
    FluidSources sources(c);  // further surges and inflow hydrographs
    if (resuming) {
        sources.resume(solver.time(), start.inflows, checkpoint_path);
        // every added particle weighs rho0 dp^3 (in Real, as built): a count times it is the
        // sum the uninterrupted run made, exactly (24-bit masses, counts far below 2^29)
        const double particle_mass = static_cast<Real>(c.solver.rho0 * c.solver.dp * c.solver.dp * c.solver.dp);
        solver.set_injected_mass(static_cast<double>(sources.added_particles()) * particle_mass);
        res.mass_start -= solver.injected_mass();  // the mass at t = 0
    }
    solver.set_inlet_holds(sources.inlet_holds());
    const FluidSources::Add add_fluid = [&](const ParticleSet& fluid) {
        solver.add_fluid(fluid);
        monitors.added(fluid);
        watch.restart();
    };

    if (resuming) {
        try {
            watch.load(start.watch);
        } catch (const std::runtime_error& e) {
            throw std::runtime_error(checkpoint_path + ": " + e.what());
        }
    }

    AtomicTextFile series(csv_path);
    auto& csv = series.stream();
    csv << std::setprecision(9);
    if (resuming && fs::exists(csv_path)) {
        // keep the rows up to the checkpoint
        std::ifstream old(csv_path);
        std::string line;
        bool header = true;
        while (std::getline(old, line)) {
            // rows are at least a step apart; the times are printed with 9 digits
            if (!header && std::stod(line.substr(0, line.find(','))) > start.time * (1 + 1e-8) + 1e-12) break;
            csv << line << "\n";
            header = false;
        }
    } else {
        if (resuming) {  // (the other series are in the checkpoint; this one is not)
            std::ostringstream w;
            w << csv_path << " was missing when the run resumed at t = " << start.time
              << " s: it holds the rows from there on only (the other series are whole)";
            run_warnings.push_back(w.str());
            if (opt.progress) std::cerr << "  warning: " << w.str() << "\n";
        }
        csv << "time_s,dt_s,kinetic_energy_J,fluid_mass_kg";
        for (const auto& n : names) csv << ",F_" << n << "_x_N,F_" << n << "_y_N,F_" << n << "_z_N";
        csv << "\n";
    }
    auto write_row = [&]() {
        const Diagnostics d = solver.diagnostics();
        csv << solver.time() << "," << solver.dt() << "," << d.kinetic_energy << "," << d.fluid_mass;
        for (const auto& f : solver.body_forces()) csv << "," << f[0] << "," << f[1] << "," << f[2];
        csv << "\n";
    };

    std::vector<std::pair<double, std::string>> pvd = start.snapshots;
    int snap = static_cast<int>(pvd.size());
    double next_out = resuming ? start.next_output : c.output.interval;
    std::size_t checkpointed_step = SIZE_MAX;
    auto checkpoint = [&]() {
        checkpointed_step = solver.step_count();
        Checkpoint k;
        k.particles = fluid_of(solver.particles());
        k.boundary_density = solver.boundary().changed_densities();
        k.boundary_selection = solver.boundary_selection();
        k.time = solver.time();
        k.steps = solver.step_count();
        k.last_dt = solver.dt();
        k.next_output = next_out;
        k.outflow_mass = solver.outflow_mass();
        k.snapshots = pvd;
        k.initial_fluid = res.fluid_particles;
        k.monitors = monitors.save();
        k.watch = watch.save();
        k.inflows = sources.save();
        k.physics = physics_fingerprint(c.solver);
        k.physics.insert(k.physics.end(), scene.begin(), scene.end());
        series.publish();  // the time series up to here survive a hard kill
        write_checkpoint(checkpoint_path, k);
    };
    // The boundary once per run (kStaticSnapshot); each snapshot holds the fluid and the copies
    // of the boundary next to it (their density and pressure), and the .pvd lists the static
    // block with every snapshot.
    const std::string static_path = (fs::path(opt.out_dir) / kStaticSnapshot).string();
    const std::array<double, 3> map_origin =
        c.terrain ? std::array<double, 3>{c.terrain->columns.frame.ox, c.terrain->columns.frame.oy, c.terrain->columns.frame.oz}
                  : std::array<double, 3>{0.0, 0.0, 0.0};
    std::vector<std::string> static_files{kStaticSnapshot};
    if (c.terrain) static_files.push_back(kSurfaceSnapshot);
    if (c.output.snapshots) {
        std::optional<ParticleSet> boundary;
        auto particles = [&]() -> const ParticleSet& {
            if (!boundary) boundary = solver.boundary().as_particles();
            return *boundary;
        };
        if (!fs::exists(static_path)) write_particles_vtp(static_path, particles(), {}, map_origin);
        const fs::path surface = fs::path(opt.out_dir) / kSurfaceSnapshot;
        if (c.terrain && !fs::exists(surface)) write_surface_vtp(surface.string(), c.terrain->columns, particles(), names);
    }
    auto write_snapshot = [&]() {
        if (!c.output.snapshots) return;
        const std::string rel = snapshot_name(snap++);
        write_particles_vtp((fs::path(opt.out_dir) / rel).string(), solver.particles(),
                            {{"mu_eff", &solver.mu_eff()}, {"strain_rate", &solver.strain_rate()}}, map_origin);
        pvd.emplace_back(solver.time(), rel);
        write_pvd((fs::path(opt.out_dir) / kSnapshotCollection).string(), pvd, static_files);
    };

    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    if (!resuming) {
        write_snapshot();
        write_row();
        monitors.sample(solver);
    }
    double last_report = 0.0, last_checkpoint = 0.0;
    const double end = c.output.end_time;
    try {
        while (solver.time() < end - 1e-12) {
            solver.step();
            monitors.after_step(solver);
            sources.after_step(solver.time(), solver.particles(), add_fluid, run_warnings, opt.progress ? &std::cerr : nullptr);
            {
                const Diagnostics d = solver.diagnostics();
                DensityDeviation dev = solver.density_deviation_detail();
                for (int k = 0; k < 3; ++k) dev.where[k] += map_origin[k];
                watch.after_step(solver.time(), d.kinetic_energy, d.max_speed, dev);
            }
            if (monitors.due(solver.time())) monitors.sample(solver);
            if (solver.step_count() % static_cast<std::size_t>(c.output.series_every_steps) == 0) write_row();
            if (solver.time() >= next_out - 1e-12) {
                write_snapshot();
                while (next_out <= solver.time() + 1e-12) next_out += c.output.interval;
                checkpoint();
            }
            if (watch.should_stop() && !sources.pending(c.output.end_time)) {  // the deposit is at rest: the run ends here
                if (c.output.snapshots && (pvd.empty() || pvd.back().first < solver.time())) write_snapshot();
                checkpoint();
                break;
            }
            if (opt.stop && opt.stop->load()) {
                checkpoint();
                res.ok = false;
                res.interrupted = true;
                res.error = "interrupted at t = " + std::to_string(solver.time()) +
                            " s; run again with --resume to continue";
                break;
            }
            const double w = elapsed();
            if (opt.checkpoint_wall_s > 0 && w - last_checkpoint > opt.checkpoint_wall_s) {
                last_checkpoint = w;
                checkpoint();
            }
            if (w - last_report > 2.0) {
                last_report = w;
                const double rate = (solver.step_count() - start.steps) / w;
                const double eta = w / (solver.time() - start.time) * (end - solver.time());
                if (opt.progress) {
                    std::ostringstream line;  // own stream: the format flags stay local
                    line << std::fixed << std::setprecision(4) << "  t = " << solver.time() << " / " << end << " s, "
                         << std::setprecision(1) << rate << " steps/s, dt = " << std::scientific << std::setprecision(2)
                         << solver.dt() << " s, ETA " << (c.output.rest.stop ? "<= " : "") << std::fixed
                         << std::setprecision(0) << eta << " s" << (c.output.rest.stop ? " (sooner once at rest)" : "") << ", Mach "
                         << std::setprecision(2) << solver.mach() << " (max " << watch.max_mach() << "), |rho/rho0 - 1| "
                         << std::setprecision(1) << 100 * solver.density_deviation() << "% (max "
                         << 100 * watch.max_density_deviation() << "%, 99% of the debris within "
                         << 100 * watch.max_density_deviation_p99() << "%)"
                         << (watch.rest_since() >= 0 ? ", coming to rest" : "");
                    if (c.solver.numerics.viscous_integration == ViscousIntegration::Implicit)
                        line << ", viscous solve " << solver.viscous_solves().last_iterations << " iterations";
                    line << "\n";
                    std::cerr << line.str();
                }
                if (!opt.progress_file.empty())
                    write_file_atomic(opt.progress_file, nlohmann::json{{"time_s", solver.time()},
                                                                        {"end_time_s", end},
                                                                        {"steps_per_s", rate},
                                                                        {"eta_s", eta},
                                                                        {"stops_at_rest", c.output.rest.stop},
                                                                        {"mach", solver.mach()},
                                                                        {"density_deviation", solver.density_deviation()}}
                                                             .dump() + "\n");
            }
        }
    } catch (const SimulationError& e) {
        res.ok = false;
        res.error = e.what();
        write_snapshot();  // the solver restored the last good state
    }
    // a run that reached its end shows its last state (end_time need not be a multiple of
    // output.interval) and keeps a checkpoint of it: `--resume` with a later end_time extends it
    // (the debris still moving, say) as if it had run on
    if (res.ok && c.output.snapshots && (pvd.empty() || pvd.back().first < solver.time() - 1e-12)) write_snapshot();
    if (res.ok && checkpointed_step != solver.step_count()) checkpoint();
    res.steps = solver.step_count();
    res.time = solver.time();
    res.wall_seconds = elapsed();
    res.mass_end = solver.diagnostics().fluid_mass;
    series.commit();

    RunSummary sum;
    sum.case_name = c.name;
    sum.case_file = fs::absolute(c.source).lexically_normal().string();
    sum.program = opt.program;
    sum.model = physics_fingerprint(c.solver);
    sum.overrides = c.overrides;
    sum.inputs = c.inputs_fingerprint;
    sum.status = res.ok ? "completed" : (res.interrupted ? "interrupted" : "unstable");
    if (!res.ok) sum.error = res.error;
    sum.fluid_particles = res.fluid_particles;
    sum.boundary_particles = res.boundary_particles;
    sum.dp_m = c.solver.dp;
    sum.smoothing_length_m = c.solver.h();
    sum.sound_speed_ms = c.solver.sound_speed;
    sum.steps = res.steps;
    sum.simulated_time_s = res.time;
    sum.wall_time_s = res.wall_seconds;
    sum.threads = thread_count();
    sum.mass_start_kg = res.mass_start;
    sum.mass_end_kg = res.mass_end;
    {
        rusage u{};
        getrusage(RUSAGE_SELF, &u);
        sum.peak_rss_bytes = 1024.0 * static_cast<double>(u.ru_maxrss);
    }
    sum.bodies = names;
    sum.release_volume_m3 = c.terrain ? c.terrain->plan.realised_volume_m3 : res.mass_start / c.solver.rho0;
    sources.summarise(solver.time(), sum);
    if (c.terrain && (!c.terrain->surges.empty() || !c.terrain->inflows.empty())) sum.injected_mass_kg = solver.injected_mass();
    if (c.terrain) {
        sum.terrain = terrain_summary(*c.terrain);
        sum.warnings.insert(sum.warnings.begin(), c.terrain->warnings.begin(), c.terrain->warnings.end());
    }
    sum.warnings.insert(sum.warnings.end(), build_warnings.begin(), build_warnings.end());
    sum.warnings.insert(sum.warnings.end(), run_warnings.begin(), run_warnings.end());
    sum.at_rest = watch.at_rest();
    if (watch.rest_since() >= 0) sum.rest_since_s = watch.rest_since();
    sum.end_reason = !res.ok ? (res.interrupted ? "interrupted" : "unstable") : (watch.should_stop() && !sources.pending(c.output.end_time) ? "at_rest" : "end_time");
    sum.max_mach = watch.max_mach();
    sum.max_density_deviation = watch.max_density_deviation();
    sum.max_density_deviation_p99 = watch.max_density_deviation_p99();
    if (watch.density_deviation_p99_since() > 0) sum.density_deviation_p99_since_s = watch.density_deviation_p99_since();
    if (watch.largest_density_deviation_time() > 0)
        sum.largest_density_deviation = DensityExtreme{watch.largest_density_deviation_time(), watch.largest_density_deviation().at_largest,
                                                       watch.largest_density_deviation().where};
    if (c.solver.numerics.viscous_integration == ViscousIntegration::Implicit) {
        const ViscousSolveStats& v = solver.viscous_solves();
        sum.viscous_solves = ViscousSolveSummary{
            v.solves, v.unconverged, v.solves ? double(v.iterations) / double(v.solves) : 0.0};
        if (v.unconverged > 0) {
            std::ostringstream w;
            w << v.unconverged << " of " << v.solves << " implicit viscous solves stopped at numerics.viscous_max_iterations = "
              << c.solver.numerics.viscous_max_iterations << " before their residual reached numerics.viscous_tolerance = "
              << c.solver.numerics.viscous_tolerance << " (the last at " << v.last_residual
              << " of the velocities): the shear stress of those steps is approximate; raise viscous_max_iterations";
            sum.warnings.push_back(w.str());
            if (opt.progress) std::cerr << "warning: " << w.str() << "\n";
        }
    }
    for (const auto& w : watch.warnings()) {
        sum.warnings.push_back(w);
        if (opt.progress) std::cerr << "warning: " << w << "\n";
    }
    if (res.ok && !watch.at_rest() && opt.progress && c.terrain)  // (box cases have no deposit maps)
        std::cerr << "note: the debris was still moving at the end (kinetic energy above " << 100 * c.output.rest.ke_fraction
                  << "% of its peak): the deposit maps show a moving flow\n";
    if (c.solver.domain.outflow) sum.outflow_mass_kg = solver.outflow_mass();
    if (monitors.maps())  // debris beyond the area's edge, still falling: by the maps' own rule, which leave it out
        sum.outside_area_kg = monitors.maps()->mass_off_the_area(solver.particles(), c.terrain->columns.frame);
    if (!res.interrupted) {
        const std::size_t before = sum.warnings.size();
        monitors.finish(solver, sum);
        if (opt.progress)  // what the figures cannot support (sections too shallow, one particle's depth on the maps)
            for (std::size_t k = before; k < sum.warnings.size(); ++k) std::cerr << "warning: " << sum.warnings[k] << "\n";
        write_monitor_files(opt.out_dir, monitors, sum, structure_footprints(c));
        std::string loaded;
        for (const std::string& name : sum.loaded_structures()) loaded += (loaded.empty() ? "" : ", ") + name;
        if (!loaded.empty() && watch.max_mach() > kLoadMachWarning) {
            std::ostringstream w;
            w << std::fixed << std::setprecision(2) << "the flow pushed on " << loaded
              << " in a run whose largest Mach number was " << watch.max_mach() << ", above the " << kLoadMachWarning
              << " weakly compressible SPH assumes: the fluid's compressibility softens an impact and the peak forces "
                 "can come out low; for design loads raise the sound speed ([sound] u_max) until the peak force no "
                 "longer changes";
            sum.warnings.push_back(w.str());
            if (opt.progress) std::cerr << "warning: " << w.str() << "\n";
        }
    }
    write_run_summary((fs::path(opt.out_dir) / kSummaryFile).string(), sum);
    if (opt.progress)
        std::cerr << c.name << ": " << (res.ok ? "completed" : (res.interrupted ? "interrupted" : "UNSTABLE")) << " at t = " << res.time << " s after "
                  << res.steps << " steps in " << res.wall_seconds << " s (peak memory "
                  << sum.peak_rss_bytes / 1048576.0 << " MiB)\n";
    return res;
}

}  // namespace debrisflow
