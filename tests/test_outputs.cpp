// A run writes what ParaView and scripts read: .vtp snapshots listed in particles.pvd,
// timeseries.csv with one force column triple per body, summary.json; no temporary files left.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include <sys/resource.h>

#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/plot.hpp"
#include "debrisflow/reporting/report.hpp"
#include "debrisflow/reporting/results_hdf5.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/qgis_style.hpp"
#include "debrisflow/terrain/vector_io.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/scenarios/checkpoint.hpp"
#include "debrisflow/scenarios/run_case.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "debrisflow/reporting/snapshots.hpp"
#include "debrisflow/scenarios/run_watch.hpp"
#include "test_support.hpp"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {
// Two checkpoints of the same run hold the same state, bit for bit (a resumed run continues
// exactly): step, time and every particle's id, position, velocity and density.
void expect_same_state(const Checkpoint& a, const Checkpoint& b) {
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.time, b.time);
    ASSERT_EQ(a.particles.size(), b.particles.size());
    for (std::size_t i = 0; i < a.particles.size(); ++i) {
        ASSERT_EQ(a.particles.id[i], b.particles.id[i]);
        ASSERT_EQ(a.particles.x[i], b.particles.x[i]);
        ASSERT_EQ(a.particles.vz[i], b.particles.vz[i]);
        ASSERT_EQ(a.particles.rho[i], b.particles.rho[i]);
    }
}

// A snapshot read back with VTK: the points and every point-data array by name.
std::map<std::string, std::vector<double>> read_snapshot(const std::string& path) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkPolyData* pd = reader->GetOutput();
    std::map<std::string, std::vector<double>> out;
    if (!pd || !pd->GetPoints()) return out;
    for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
        double x[3];
        pd->GetPoint(i, x);
        for (int a = 0; a < 3; ++a) out[std::string("point_") + "xyz"[a]].push_back(x[a]);
    }
    vtkPointData* d = pd->GetPointData();
    for (int k = 0; k < d->GetNumberOfArrays(); ++k) {
        vtkDataArray* a = d->GetArray(k);
        if (!a) continue;
        auto& v = out[a->GetName()];
        for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
            for (int c = 0; c < a->GetNumberOfComponents(); ++c) v.push_back(a->GetComponent(i, c));
    }
    return out;
}

// The fluid snapshot particles.pvd lists at time t (to tol), relative to the run folder, or "".
std::string snapshot_at(const std::string& dir, double t, double tol = 1e-6) {
    const std::string text = test::read_file(dir + "/particles.pvd");
    for (std::size_t at = text.find("timestep=\""); at != std::string::npos; at = text.find("timestep=\"", at + 1)) {
        const std::size_t end = text.find('\n', at), file = text.find("part=\"0\" file=\"", at);
        if (file > end || std::abs(std::stod(text.substr(at + 10)) - t) > tol) continue;
        const std::size_t from = file + std::string("part=\"0\" file=\"").size();
        return text.substr(from, text.find('"', from) - from);
    }
    return "";
}

// Two snapshots hold the same fields with the same values, bit for bit.
void expect_same_snapshot(const std::string& a, const std::string& b) {
    const auto fa = read_snapshot(a), fb = read_snapshot(b);
    std::string names;
    for (const auto& [n, v] : fa) names += n + " (" + std::to_string(v.size()) + ") ";
    ASSERT_TRUE(fa.count("mu_eff") && fa.count("strain_rate") && fa.count("density")) << a << ": " << names;
    ASSERT_EQ(fa.size(), fb.size()) << a << " / " << b;
    for (const auto& [name, va] : fa) {
        ASSERT_TRUE(fb.count(name)) << name;
        const auto& vb = fb.at(name);
        ASSERT_EQ(va.size(), vb.size()) << name;
        std::size_t differ = 0, first = va.size();
        for (std::size_t i = 0; i < va.size(); ++i)
            if (va[i] != vb[i] && !(std::isnan(va[i]) && std::isnan(vb[i]))) {
                if (differ++ == 0) first = i;
            }
        EXPECT_EQ(differ, 0u) << "field " << name << ": " << differ << " of " << va.size() << " values differ (first at "
                              << first << ": " << (first < va.size() ? va[first] : 0) << " vs "
                              << (first < vb.size() ? vb[first] : 0) << ")";
    }
}
}  // namespace

TEST(Outputs, RunWritesSnapshotsSeriesAndSummary) {
    CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", 0.02);
    c.output.end_time = 0.01;
    c.output.interval = 0.005;
    const std::string out = (fs::temp_directory_path() / "debrisflow_outputs").string();
    fs::remove_all(out);
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_TRUE(r.ok) << r.error;
    std::ifstream pvd(out + "/particles.pvd");
    std::stringstream ss;
    ss << pvd.rdbuf();
    const std::string text = ss.str();
    int listed = 0;
    int static_listed = 0;
    for (std::size_t at = text.find("part=\"0\""); at != std::string::npos; at = text.find("part=\"0\"", at + 1)) ++listed;
    for (std::size_t at = text.find("part=\"1\" file=\"snapshots/boundary.vtp\""); at != std::string::npos;
         at = text.find("part=\"1\" file=\"snapshots/boundary.vtp\"", at + 1))
        ++static_listed;
    EXPECT_EQ(listed, 3);         // t = 0, 0.005, 0.01
    EXPECT_EQ(static_listed, 3);  // the boundary, written once, with every snapshot
    EXPECT_TRUE(fs::exists(out + "/snapshots/boundary.vtp"));
    EXPECT_TRUE(fs::exists(out + "/snapshots/particles_00002.vtp"));
    EXPECT_GT(fs::file_size(out + "/snapshots/particles_00000.vtp"), 1000u);
    std::ifstream csv(out + "/timeseries.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "time_s,dt_s,kinetic_energy_J,fluid_mass_kg,F_tank_x_N,F_tank_y_N,F_tank_z_N,"
                      "F_right_wall_x_N,F_right_wall_y_N,F_right_wall_z_N");
    const RunSummary j = read_run_summary(out + "/summary.json");
    EXPECT_EQ(j.status, "completed");
    EXPECT_EQ(j.fluid_particles, r.fluid_particles);
    EXPECT_EQ(j.mass_start_kg, j.mass_end_kg);  // no fluid leaves a closed box: the same sum of the same masses
    EXPECT_NEAR(j.mass_start_kg, 1000.0 * 0.3 * 0.2 * 0.3, 1e-3);  // rho0 x fluid volume
    // the JSON mapping round-trips
    const RunSummary back = nlohmann::json(j).get<RunSummary>();
    EXPECT_EQ(nlohmann::json(back), nlohmann::json(j));
    // the density's 99th percentile: in the report as the summary has it; a summary written before
    // it was kept, or a run resumed from a checkpoint that did not keep it, says so
    ASSERT_TRUE(j.max_density_deviation_p99);
    EXPECT_FALSE(j.density_deviation_p99_since_s);
    auto report_with = [&](const std::function<void(nlohmann::json&)>& edit) {
        nlohmann::json s = nlohmann::json(j);
        edit(s);
        std::ofstream(out + "/summary.json") << s.dump();
        return test::read_file(write_run_report(out));
    };
    const std::string p99_row = "99% of the debris within";
    const std::string now = report_with([](nlohmann::json&) {});
    EXPECT_EQ(now.find("not recorded"), std::string::npos);
    const std::string old = report_with([](nlohmann::json& s) { s.erase("max_density_deviation_p99"); });
    EXPECT_NE(old.find("not recorded (a summary of before 2026-12-24)", old.find(p99_row)), std::string::npos);
    const std::string resumed = report_with([](nlohmann::json& s) { s["density_deviation_p99_since_s"] = 1.5; });
    EXPECT_NE(resumed.find("(from t = 1.5 s: resumed from a checkpoint that did not keep it)", resumed.find(p99_row)),
              std::string::npos);
    for (const auto& e : fs::recursive_directory_iterator(out)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    // a series file cut in the middle of a row (damaged after the run): the report names it and
    // the line instead of plotting what is left
    const std::string series = test::read_file(out + "/balance.csv");
    ASSERT_GT(series.size(), 40u);
    std::ofstream(out + "/balance.csv") << series.substr(0, series.size() - 15);
    std::string cut;
    try {
        write_run_report(out);
    } catch (const std::exception& e) {
        cut = e.what();
    }
    EXPECT_NE(cut.find("balance.csv: line "), std::string::npos) << cut;
    EXPECT_NE(cut.find("the file is truncated or damaged"), std::string::npos) << cut;
}

// An end_time that is not a multiple of output.interval still leaves its last state: snapshots
// at 0, 0.005 and 0.01 s from the interval, and one at the end, 0.012 s.
TEST(Outputs, TheLastStateIsWrittenWhenTheEndIsNotOnTheInterval) {
    CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", 0.02);
    c.output.end_time = 0.012;
    c.output.interval = 0.005;
    const std::string out = (fs::temp_directory_path() / ("debrisflow_outputs_end_" + std::to_string(::getpid()))).string();
    fs::remove_all(out);
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_TRUE(r.ok) << r.error;
    const std::string text = test::read_file(out + "/particles.pvd");
    int listed = 0;
    double last = -1;
    for (std::size_t at = text.find("timestep=\""); at != std::string::npos; at = text.find("timestep=\"", at + 1))
        if (text.find("part=\"0\"", at) < text.find("\n", at)) {
            ++listed;
            last = std::stod(text.substr(at + 10));
        }
    EXPECT_EQ(listed, 4) << text;
    EXPECT_NEAR(last, r.time, 1e-6 * r.time) << text;  // the .pvd's 6 digits
    EXPECT_NEAR(r.time, 0.012, c.solver.numerics.dt_max) << text;
    EXPECT_TRUE(fs::exists(out + "/snapshots/particles_00003.vtp"));
    fs::remove_all(out);
}

TEST(Outputs, InterruptedRunResumesToTheSameResult) {
    // with the shear stress explicit and solved implicitly (its solves carry no state of their own)
    for (const ViscousIntegration viscous : {ViscousIntegration::Explicit, ViscousIntegration::Implicit}) {
        const std::string scheme = viscous_integrations().name_of(viscous);
        SCOPED_TRACE(scheme);
        CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", 0.02);
        c.output.end_time = 0.01;
        c.output.interval = 0.004;
        c.solver.numerics.viscous_integration = viscous;
        const fs::path tmp = fs::temp_directory_path();
        const std::string whole = (tmp / ("debrisflow_whole_" + scheme)).string(),
                          parts = (tmp / ("debrisflow_parts_" + scheme)).string();
        fs::remove_all(whole);
        fs::remove_all(parts);
        ASSERT_TRUE(run_case(c, test::quiet(whole)).ok);
        // a stop request: the run ends after its current step with a checkpoint
        std::atomic<bool> stop{true};
        const RunResult first = run_case(c, test::quiet(parts, false, &stop));
        ASSERT_TRUE(first.interrupted);
        ASSERT_EQ(first.steps, 1u);
        EXPECT_EQ(read_run_summary(parts + "/summary.json").status, "interrupted");
        const RunResult second = run_case(c, test::quiet(parts, true));
        ASSERT_TRUE(second.ok) << second.error;
        const Checkpoint a = read_checkpoint(whole + "/checkpoint.bin"), b = read_checkpoint(parts + "/checkpoint.bin");
        expect_same_state(a, b);
        auto lines = [](const std::string& f) {
            std::ifstream in(f);
            std::string l;
            std::size_t n = 0;
            while (std::getline(in, l)) ++n;
            return n;
        };
        EXPECT_EQ(lines(whole + "/timeseries.csv"), lines(parts + "/timeseries.csv"));
        ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
        // every snapshot after the resume, field by field (mu_eff and strain_rate included)
        for (std::size_t k = 1; k < a.snapshots.size(); ++k)
            expect_same_snapshot(whole + "/" + a.snapshots[k].second, parts + "/" + b.snapshots[k].second);
        // the summary gives the solves (and round-trips them) only when they were made
        const RunSummary j = read_run_summary(whole + "/summary.json");
        EXPECT_EQ(j.viscous_solves.has_value(), viscous == ViscousIntegration::Implicit);
        if (j.viscous_solves) {
            EXPECT_EQ(j.viscous_solves->solves, 2 * j.steps);  // the predictor's and the corrector's
            EXPECT_EQ(j.viscous_solves->unconverged, 0u);
            EXPECT_EQ(nlohmann::json(nlohmann::json(j).get<RunSummary>()), nlohmann::json(j));
        }
    }
}

namespace {

// The resume tests' run: the hydrostatic tank at dp = 0.02 m for 0.01 s.
CaseDefinition small_tank() {
    CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", 0.02);
    c.output.end_time = 0.01;
    c.output.interval = 0.004;
    return c;
}

// Runs c into a fresh dir and stops it after its first step (a checkpoint to resume from).
bool interrupted_after_one_step(const CaseDefinition& c, const std::string& dir) {
    fs::remove_all(dir);
    std::atomic<bool> stop{true};
    return run_case(c, test::quiet(dir, false, &stop)).interrupted;
}

// What resuming c from dir says: "" when it completes, else the error (returned or thrown).
std::string resume_message(const CaseDefinition& c, const std::string& dir) {
    try {
        const RunResult r = run_case(c, test::quiet(dir, true));
        return r.ok ? std::string() : r.error;
    } catch (const std::exception& e) {
        return e.what();
    }
}

}  // namespace

TEST(Outputs, ACorruptCheckpointOrAChangedModelIsRefusedOnResume) {
    const CaseDefinition c = small_tank();
    const std::string dir = (fs::temp_directory_path() / "debrisflow_resume_checks").string();
    ASSERT_TRUE(interrupted_after_one_step(c, dir));
    const std::string ck = dir + "/checkpoint.bin";
    const auto message = [&](const CaseDefinition& cc) { return resume_message(cc, dir); };
    // the model changed: the message names what changed (mu) and the way out
    CaseDefinition other = c;
    other.solver.rheology.mu *= 2;
    const std::string changed = message(other);
    EXPECT_NE(changed.find("material.mu"), std::string::npos) << changed;
    EXPECT_NE(changed.find("without --resume"), std::string::npos) << changed;
    // one flipped bit anywhere in the payload (here in the middle of the particle data): the checksum
    std::string bytes;
    {
        std::ifstream in(ck, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    ASSERT_GT(bytes.size(), 100u);
    const std::string good = bytes;
    bytes[bytes.size() / 2] ^= 0x10;
    {
        std::ofstream out(ck, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    const std::string flipped = message(c);
    EXPECT_NE(flipped.find("checksum mismatch"), std::string::npos) << flipped;
    // a truncated file
    {
        std::ofstream out(ck, std::ios::binary | std::ios::trunc);
        out.write(good.data(), static_cast<std::streamsize>(good.size() - 5));
    }
    const std::string cut = message(c);
    EXPECT_TRUE(cut.find("truncated") != std::string::npos || cut.find("checksum") != std::string::npos) << cut;
    // a NaN coordinate under a valid checksum (a file written by something else): a damaged
    // checkpoint, not an unstable run
    {
        std::ofstream(ck, std::ios::binary | std::ios::trunc).write(good.data(), static_cast<std::streamsize>(good.size()));
        Checkpoint k = read_checkpoint(ck);
        k.particles.x[3] = std::numeric_limits<Real>::quiet_NaN();
        write_checkpoint(ck, k);
    }
    const std::string nan = message(c);
    EXPECT_NE(nan.find("non-finite value (x of particle 3"), std::string::npos) << nan;
    EXPECT_EQ(nan.find("unstable"), std::string::npos) << nan;
    // the monitors' sampling interval set to another value (the series mixed two intervals);
    // a defaulted one (end_time / 200 here) stays the checkpoint's when end_time grows
    const auto restore = [&] { std::ofstream(ck, std::ios::binary | std::ios::trunc).write(good.data(), static_cast<std::streamsize>(good.size())); };
    restore();
    CaseDefinition sampled = c;
    sampled.monitors.interval_s = 0.002;
    const std::string interval = message(sampled);
    EXPECT_NE(interval.find("monitors.interval changed since the checkpoint was written: its series were sampled every 5e-05 s, the "
                            "case says 0.002 s"),
              std::string::npos)
        << interval;
    restore();
    CaseDefinition longer = c;
    longer.output.end_time = 0.02;
    EXPECT_EQ(message(longer), "");
    // a deleted time series: resumed, and the summary says what it holds
    restore();
    fs::remove(dir + "/timeseries.csv");
    EXPECT_EQ(message(c), "");
    const RunSummary after = read_run_summary(dir + "/summary.json");
    EXPECT_TRUE(std::any_of(after.warnings.begin(), after.warnings.end(),
                            [](const std::string& w) { return w.find("timeseries.csv was missing when the run resumed") != std::string::npos; }));
    // the intact file resumes
    restore();
    EXPECT_EQ(message(c), "");
}

// The checkpoint holds the scene it ran on (scene_fingerprint(): each body's particle count and
// positions, and the release's): resuming on a moved dam, another release or a smaller area of
// interest is refused and the message names what moved; the same case resumes, and so does a
// checkpoint written before scenes were stored (no scene lines).
TEST(Outputs, AResumeOnAnotherTerrainStructureOrReleaseIsRefused) {
    const fs::path tmp = fs::temp_directory_path() / "debrisflow_resume_scene";
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    const std::string dir = (tmp / "run").string(), release = test::sample("catchment/release.geojson");
    auto case_with = [&](double crest_x, const std::string& release_file) {
        const std::string path = (tmp / "case.toml").string();
        std::ofstream(path) << "[case]\nname = \"resume_scene\"\n[terrain]\ndem = \"" << test::sample("catchment/catchment.tif")
                            << "\"\naoi_file = \"" << test::sample("catchment/aoi.geojson") << "\"\nheadroom = 30.0\n"
                            << "[release]\nfile = \"" << release_file << "\"\ndepth = 3.0\n"
                            << "[[check_dam]]\nname = \"Dam2\"\ncrest = [[" << crest_x << ", 5100120.0], [" << crest_x
                            << ", 5100180.0]]\nheight = 8.0\nthickness = 3.0\n"
                            << "[material]\nrho0 = 2000.0\nrheology = \"modified_hbp\"\nmu = 97.0\nn = 1.05\nm = 0.15\n"
                            << "phi_deg = 20.0\nc = 4000.0\n[numerics]\ndp = 2.0\n[output]\nend_time = 0.2\ninterval = 0.1\n";
        return load_case(path);
    };
    const CaseDefinition c = case_with(600330.0, release);
    ASSERT_TRUE(interrupted_after_one_step(c, dir));
    const std::string ck = dir + "/checkpoint.bin";
    const auto is_scene = [](const std::string& l) { return l.rfind(kSceneLine, 0) == 0; };
    const Checkpoint k = read_checkpoint(ck);
    EXPECT_EQ(std::count_if(k.physics.begin(), k.physics.end(), is_scene), 3);  // the terrain, Dam2, the release
    // the dam moved 150 m upstream: named, with the way out; the terrain's columns are those of before
    const std::string moved = resume_message(case_with(600180.0, release), dir);
    EXPECT_NE(moved.find("scene changed"), std::string::npos) << moved;
    EXPECT_NE(moved.find("'Dam2'"), std::string::npos) << moved;
    EXPECT_EQ(moved.find("'terrain'"), std::string::npos) << moved;
    EXPECT_NE(moved.find("without --resume"), std::string::npos) << moved;
    // the release polygon 40 m further down: the same depth and Cs (the model), another scene
    {
        std::ifstream in(release);
        nlohmann::json j = nlohmann::json::parse(in);
        for (auto& ring : j["features"][0]["geometry"]["coordinates"])
            for (auto& pt : ring) pt[0] = pt[0].get<double>() + 40.0;
        std::ofstream((tmp / "shifted.geojson").string()) << j.dump();
    }
    const std::string shifted = resume_message(case_with(600330.0, (tmp / "shifted.geojson").string()), dir);
    EXPECT_NE(shifted.find("the release"), std::string::npos) << shifted;
    EXPECT_EQ(shifted.find("'Dam2'"), std::string::npos) << shifted;
    // the same case resumes
    EXPECT_EQ(resume_message(case_with(600330.0, release), dir), "");
    // a checkpoint without scene lines (written before 2026-12-25) resumes as before
    ASSERT_TRUE(interrupted_after_one_step(c, dir));
    Checkpoint old = read_checkpoint(ck);
    old.physics.erase(std::remove_if(old.physics.begin(), old.physics.end(), is_scene), old.physics.end());
    write_checkpoint(ck, old);
    EXPECT_EQ(resume_message(case_with(600180.0, release), dir), "");
}

// The checkpoint's model lines name the choices (kernel, diffusion, integrator, ...) as a case
// file does; a checkpoint of the older format, which held their enum codes, still resumes, and
// a changed choice is named in the refusal.
TEST(Outputs, ACheckpointNamesItsChoicesAndOneWithTheOlderCodesStillResumes) {
    const CaseDefinition c = small_tank();
    const std::string dir = (fs::temp_directory_path() / "debrisflow_resume_codes").string();
    ASSERT_TRUE(interrupted_after_one_step(c, dir));
    const std::string ck = dir + "/checkpoint.bin";
    Checkpoint k = read_checkpoint(ck);
    const auto has = [&](const std::string& line) {
        return std::find(k.physics.begin(), k.physics.end(), line) != k.physics.end();
    };
    EXPECT_TRUE(has("numerics.kernel = wendland"));
    EXPECT_TRUE(has("numerics.density_diffusion = " + density_diffusion_name(c.solver.numerics.diffusion)));
    EXPECT_TRUE(has("numerics.integrator = " + integrators().name_of(c.solver.numerics.integrator)));
    EXPECT_TRUE(has("numerics.viscous_limit = rate_dependent"));
    EXPECT_TRUE(has("numerics.delta = 0.1"));  // the shortest text of the number, not 0.10000000000000001
    const auto phi = std::find_if(k.physics.begin(), k.physics.end(),
                                  [](const std::string& l) { return l.rfind("material.phi_deg = ", 0) == 0; });
    ASSERT_NE(phi, k.physics.end());
    EXPECT_NEAR(std::stod(phi->substr(19)), c.solver.rheology.phi * 180.0 / M_PI, 1e-12);
    // the older format: the numbers with 17 digits, the friction angle in radians, the choices by
    // their enum codes
    for (std::string& line : k.physics) {
        const auto eq = line.find(" = ");
        char* end = nullptr;
        const double v = std::strtod(line.c_str() + eq + 3, &end);
        if (*end == '\0') {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.17g", line.rfind("material.phi_deg", 0) == 0 ? c.solver.rheology.phi : v);
            line = (line.rfind("material.phi_deg", 0) == 0 ? std::string("material.phi") : line.substr(0, eq)) + " = " + buf;
        }
        const auto code = [&](const std::string& key, int value) {
            if (line.rfind(key + " = ", 0) == 0) line = key + " = " + std::to_string(value);
        };
        code("numerics.kernel", static_cast<int>(c.solver.numerics.kernel));
        code("numerics.density_diffusion", static_cast<int>(c.solver.numerics.diffusion));
        code("numerics.viscous_limit", static_cast<int>(c.solver.numerics.viscous_limit));
        code("numerics.integrator", static_cast<int>(c.solver.numerics.integrator));
        code("numerics.viscous_stabilisation", c.solver.numerics.viscous_stabilisation ? 1 : 0);
    }
    EXPECT_FALSE(has("numerics.kernel = wendland"));
    EXPECT_TRUE(has("numerics.delta = 0.10000000000000001"));
    write_checkpoint(ck, k);
    const auto message = [&](const CaseDefinition& cc) { return resume_message(cc, dir); };
    // a changed choice is named by its names on both sides (the old code read as its name)
    CaseDefinition other = c;
    other.solver.numerics.integrator =
        c.solver.numerics.integrator == Integrator::Leapfrog ? Integrator::Symplectic : Integrator::Leapfrog;
    const std::string changed = message(other);
    EXPECT_NE(changed.find("numerics.integrator = " + integrators().name_of(c.solver.numerics.integrator) +
                           " -> numerics.integrator = " + integrators().name_of(other.solver.numerics.integrator)),
              std::string::npos)
        << changed;
    EXPECT_EQ(message(c), "");
}

// A terrain run stopped at t = 0.7 s (a run to that end time), then interrupted five times after
// one step each and resumed ends in the same state as the uninterrupted run, bit for bit: the
// fluid, the densities of the boundary particles (kept in the static store; the checkpoint holds
// those that changed) and the boundary selection (kept between selections: a resume that
// selected anew would work on other copies in another order). Under both integrators.
TEST(Outputs, TerrainRunResumesBitIdenticallyAfterInterruptions) {
    for (const Integrator integrator : test::kIntegrators) {  // the figures under both integrators
        SCOPED_TRACE(test::name(integrator));
        CaseDefinition c = load_case(test::sample("catchment/one_dam.toml"),
                                     {"numerics.dp=2.0", "output.end_time=1.5", "output.interval=0.5"});
        c.solver.numerics.integrator = integrator;
        const fs::path tmp = fs::temp_directory_path();
        const std::string whole = (tmp / "debrisflow_terrain_whole").string(), parts = (tmp / "debrisflow_terrain_parts").string();
        fs::remove_all(whole);
        fs::remove_all(parts);
        ASSERT_TRUE(run_case(c, test::quiet(whole)).ok);
        CaseDefinition early = c;
        early.output.end_time = 0.7;  // the debris is moving by then
        ASSERT_TRUE(run_case(early, test::quiet(parts)).ok);
        std::atomic<bool> stop{true};
        for (int k = 0; k < 5; ++k) ASSERT_TRUE(run_case(c, test::quiet(parts, true, &stop)).interrupted);
        const RunResult last = run_case(c, test::quiet(parts, true));
        ASSERT_TRUE(last.ok) << last.error;
        const Checkpoint a = read_checkpoint(whole + "/checkpoint.bin"), b = read_checkpoint(parts + "/checkpoint.bin");
        ASSERT_GT(a.particles.size(), 100u);
        expect_same_state(a, b);
        ASSERT_FALSE(a.boundary_density.empty());
        EXPECT_EQ(a.boundary_density, b.boundary_density);
        EXPECT_EQ(a.boundary_selection.ids, b.boundary_selection.ids);
        EXPECT_EQ(a.boundary_selection.drift, b.boundary_selection.drift);
        EXPECT_EQ(a.last_dt, b.last_dt);  // the leapfrog's next step spans it
        EXPECT_EQ(read_run_summary(whole + "/summary.json").sections.at(0).volume_m3,
                  read_run_summary(parts + "/summary.json").sections.at(0).volume_m3);
        // the snapshots after the resumes, field by field (mu_eff and strain_rate of the wall copies too);
        // the parts' run holds one more, of its end at 0.7 s, so they are matched by time (each
        // written at the first step past its interval: within a step of it)
        for (const double t : {1.0, 1.5}) {
            const std::string wa = snapshot_at(whole, t, 0.05), pa = snapshot_at(parts, t, 0.05);
            ASSERT_FALSE(wa.empty() || pa.empty()) << t;
            expect_same_snapshot(whole + "/" + wa, parts + "/" + pa);
        }
        EXPECT_FALSE(snapshot_at(parts, 0.7, 0.05).empty());  // where the first part of it ended (within a step)
        EXPECT_TRUE(snapshot_at(whole, 0.7, 0.05).empty());
    }
}

// A second surge ([[surge]]) upstream of the release starts at 2 s: before, only the release
// moves; at its start its particles join (ids of their own), its mass counts in the balance
// (injected_mass_kg; the balance error stays at rounding), the summary gives each release's
// volume, and a run interrupted before the start and stopped exactly at it resumes to the
// uninterrupted run's state, bit for bit.
TEST(Surges, ASecondSurgeStartsOnTimeCountsInTheBalanceAndResumesBitIdentically) {
    std::string text = test::read_file(test::sample("catchment/one_dam.toml"));
    text += "\n[[surge]]\nname = \"second\"\nstart = 2.0\ndepth = 4.0\n"
            "polygon = [[600004.0, 5100140.0], [600026.0, 5100140.0], [600026.0, 5100160.0], [600004.0, 5100160.0]]\n";
    const CaseDefinition c = parse_case(text, test::sample("catchment/one_dam.toml"),
                                        {"numerics.dp=2.0", "output.end_time=3.0", "output.interval=0.5"});
    ASSERT_EQ(c.terrain->surges.size(), 1u);
    const Surge& sg = c.terrain->surges[0];
    EXPECT_EQ(sg.plan.particles, 11u * 10u * 2u);  // 22 m x 20 m (columns with centres inside) x 2 layers
    const fs::path tmp = fs::temp_directory_path();
    const std::string whole = (tmp / "debrisflow_surge_whole").string(), parts = (tmp / "debrisflow_surge_parts").string();
    fs::remove_all(whole);
    fs::remove_all(parts);
    ASSERT_TRUE(run_case(c, test::quiet(whole)).ok);
    const RunSummary j = read_run_summary(whole + "/summary.json");
    ASSERT_EQ(j.surges.size(), 2u);
    EXPECT_EQ(j.surges[0].name, "release");
    EXPECT_EQ(j.surges[1].name, "second");
    EXPECT_TRUE(j.surges[1].started);
    const double dp3 = 8.0, m = c.solver.rho0 * dp3;
    EXPECT_NEAR(j.surges[1].volume_m3, static_cast<double>(sg.plan.particles) * dp3, 1e-9);
    EXPECT_NEAR(j.surges[1].requested_volume_m3, 22.0 * 20.0 * 4.0, 1e-6);
    ASSERT_TRUE(j.injected_mass_kg && j.release_volume_m3 && j.mass_error);
    EXPECT_NEAR(*j.injected_mass_kg, static_cast<double>(sg.plan.particles) * m, 1e-6 * m);
    EXPECT_NEAR(*j.release_volume_m3, j.surges[0].volume_m3 + j.surges[1].volume_m3, 1e-9);
    EXPECT_LT(std::abs(*j.mass_error), 1e-6);
    // the fluid at the end: both releases, less what left the area
    const Checkpoint a = read_checkpoint(whole + "/checkpoint.bin");
    const double left = j.outflow_mass_kg.value_or(0.0) / m;
    EXPECT_NEAR(static_cast<double>(a.particles.count(Kind::Fluid)) + left,
                static_cast<double>(c.terrain->plan.particles + sg.plan.particles), 1e-6);
    // its particles carry ids after every other
    std::uint32_t max_id = 0;
    for (std::size_t i = 0; i < a.particles.size(); ++i)
        if (a.particles.kind[i] == Kind::Fluid) max_id = std::max(max_id, a.particles.id[i]);
    EXPECT_EQ(max_id + 1, c.terrain->boundary_particles + c.terrain->plan.particles + sg.plan.particles);
    // interrupted before the start, stopped at it, resumed across it
    CaseDefinition early = c;
    early.output.end_time = 1.0;
    ASSERT_TRUE(run_case(early, test::quiet(parts)).ok);
    std::atomic<bool> stop{true};
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(run_case(c, test::quiet(parts, true, &stop)).interrupted);
    CaseDefinition at = c;
    at.output.end_time = 2.0;
    ASSERT_TRUE(run_case(at, test::quiet(parts, true)).ok);
    EXPECT_TRUE(read_run_summary(parts + "/summary.json").surges.at(1).started);
    const RunResult last = run_case(c, test::quiet(parts, true));
    ASSERT_TRUE(last.ok) << last.error;
    const Checkpoint b = read_checkpoint(parts + "/checkpoint.bin");
    expect_same_state(a, b);
    EXPECT_EQ(a.boundary_density, b.boundary_density);
    const RunSummary jb = read_run_summary(parts + "/summary.json");
    ASSERT_TRUE(jb.injected_mass_kg && jb.mass_error);
    EXPECT_EQ(*jb.injected_mass_kg, *j.injected_mass_kg);
    EXPECT_EQ(*jb.mass_error, *j.mass_error);
    EXPECT_EQ(jb.mass_start_kg, j.mass_start_kg);
    EXPECT_EQ(j.sections.at(0).volume_m3, jb.sections.at(0).volume_m3);
}

// A surge placed on debris that is still there is run but said so; a run that is at rest does
// not end before a surge still to come (its start before the end time) has started and settled.
TEST(Surges, ASurgeOnDebrisWarnsAndARunAtRestWaitsForTheNextSurge) {
    std::string text = test::read_file(test::sample("catchment/one_dam.toml"));
    text += "\n[[surge]]\nname = \"on top\"\nstart = 0.2\ndepth = 2.0\nfile = \"release.geojson\"\n";
    const CaseDefinition c = parse_case(text, test::sample("catchment/one_dam.toml"),
                                        {"numerics.dp=2.0", "output.end_time=0.5", "output.interval=0.5"});
    const std::string out = (fs::temp_directory_path() / "debrisflow_surge_on_debris").string();
    fs::remove_all(out);
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const RunSummary j = read_run_summary(out + "/summary.json");
    const bool warned = std::any_of(j.warnings.begin(), j.warnings.end(), [](const std::string& w) {
        return w.find("surge 'on top'") != std::string::npos && w.find("within dp/2 of debris") != std::string::npos;
    });
    EXPECT_TRUE(warned);
    // the rest rule: restart() forgets the rest the run had reached
    RestRule rule;
    rule.stop = true;
    rule.duration_s = 1.0;
    RunWatch w(rule, 50.0);
    w.after_step(0.0, 100.0, 1.0, {0.0});  // the peak
    for (double t = 0.1; t < 3.0; t += 0.1) w.after_step(t, 0.0, 0.0, {0.0});
    ASSERT_TRUE(w.should_stop());
    w.restart();  // a surge starts
    EXPECT_FALSE(w.should_stop());
}

TEST(Surges, ErrorsNameTheSurgeAndTheKey) {
    const std::string base = test::read_file(test::sample("catchment/one_dam.toml"));
    const std::string poly = "polygon = [[600004.0, 5100140.0], [600026.0, 5100140.0], [600026.0, 5100160.0], [600004.0, 5100160.0]]\n";
    auto message = [&](const std::string& surges) -> std::string {
        try {
            parse_case(base + surges, test::sample("catchment/one_dam.toml"), {"numerics.dp=2.0"});
        } catch (const std::exception& e) {
            return e.what();
        }
        return "";
    };
    std::string m = message("\n[[surge]]\ndepth = 4.0\n" + poly);
    EXPECT_NE(m.find("surge[0].start"), std::string::npos) << m;
    m = message("\n[[surge]]\nstart = -1.0\ndepth = 4.0\n" + poly);
    EXPECT_NE(m.find("surge[0].start"), std::string::npos) << m;
    m = message("\n[[surge]]\nstart = 1.0\n" + poly);
    EXPECT_NE(m.find("surge[0].depth"), std::string::npos) << m;
    m = message("\n[[surge]]\nname = \"a\"\nstart = 1.0\ndepth = 4.0\n" + poly + "\n[[surge]]\nname = \"a\"\nstart = 2.0\ndepth = 4.0\n" + poly);
    EXPECT_NE(m.find("surge[1].name"), std::string::npos) << m;
    m = message("\n[[surge]]\nstart = 1.0\ndepth = 4.0\npolygon = [[590000.0, 5100140.0], [590020.0, 5100140.0], [590020.0, 5100160.0]]\n");
    EXPECT_NE(m.find("surge[0]"), std::string::npos) << m;
    m = message("\n[[surge]]\nstart = 1.0\ndepth = 4.0\nspeed = 3.0\n" + poly);
    EXPECT_NE(m.find("surge[0].speed"), std::string::npos) << m;
    // a box case has no surges
    const std::string box = test::read_file(test::sample("verification/hydrostatic_tank.toml"));
    try {
        parse_case(box + "\n[[surge]]\nstart = 1.0\ndepth = 1.0\n", "tank.toml");
        ADD_FAILURE() << "a surge in a box case";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("'surge': needs a [terrain] table"), std::string::npos) << e.what();
    }
}

// A run with stop_at_rest ends once the debris is at rest for rest_duration, says so in the
// summary (end_reason, at_rest, rest_since_s) and leaves its checkpoint there; without it the
// run goes on to end_time and still says whether the debris was at rest. The fluid of the
// hydrostatic tank at rest moves at mm/s: at rest against 1 m/s, moving against 1e-9 m/s.
TEST(Outputs, ARunEndsWhenTheDebrisIsAtRest) {
    CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", 0.02);
    c.output.end_time = 0.2;
    c.output.snapshots = false;
    c.output.rest.ke_fraction = 0.0;
    c.output.rest.speed = 1.0;
    c.output.rest.duration_s = 0.02;
    c.output.rest.stop = true;
    const std::string out = (fs::temp_directory_path() / "debrisflow_at_rest").string();
    fs::remove_all(out);
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_TRUE(r.ok) << r.error;
    const RunSummary s = read_run_summary(out + "/summary.json");
    EXPECT_EQ(s.end_reason, "at_rest");
    EXPECT_TRUE(s.at_rest);
    ASSERT_TRUE(s.rest_since_s.has_value());
    EXPECT_GE(r.time - *s.rest_since_s, 0.02);
    EXPECT_LT(r.time, 0.05);  // ended long before end_time
    EXPECT_NEAR(read_checkpoint(out + "/checkpoint.bin").time, r.time, 1e-12);

    c.output.rest.stop = false;
    fs::remove_all(out);
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const RunSummary on = read_run_summary(out + "/summary.json");
    EXPECT_EQ(on.end_reason, "end_time");
    EXPECT_TRUE(on.at_rest);
    EXPECT_GE(on.simulated_time_s, 0.2 - 1e-9);

    c.output.rest.speed = 1e-9;
    fs::remove_all(out);
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const RunSummary moving = read_run_summary(out + "/summary.json");
    EXPECT_EQ(moving.end_reason, "end_time");
    EXPECT_FALSE(moving.at_rest);
    EXPECT_FALSE(moving.rest_since_s.has_value());
    fs::remove_all(out);
}

// The particle fields are listed once (ParticleSet::for_each_field): a field added to the set
// is reserved, appended, permuted, counted, stepped through the solver, checkpointed and
// written to the snapshot like the built-in ones.
TEST(ParticleFields, AnAddedFieldIsCarriedEverywhere) {
    CaseDefinition c = test::load_sample("verification/hydrostatic_tank.toml", 0.02);
    ParticleSet ps = build_particles(c);
    const std::size_t n = ps.size();
    const std::size_t bytes_before = ps.bytes();
    RealArray& tracer = ps.add_field("tracer", "K");
    for (std::size_t i = 0; i < n; ++i) tracer[i] = static_cast<Real>(0.5 * ps.id[i]);
    auto follows_id = [](const ParticleSet& s) {  // tracer == id / 2 for every particle
        const RealArray* t = s.field("tracer");
        if (!t || t->size() != s.size()) return false;
        for (std::size_t i = 0; i < s.size(); ++i)
            if ((*t)[i] != static_cast<Real>(0.5 * s.id[i])) return false;
        return true;
    };
    EXPECT_EQ(ps.bytes(), bytes_before + n * sizeof(Real));
    EXPECT_THROW(ps.add_field("tracer", ""), std::invalid_argument);
    EXPECT_THROW(ps.add_field("density", ""), std::invalid_argument);
    ps.reserve(2 * n);
    EXPECT_GE(ps.field("tracer")->capacity(), 2 * n);
    // permute: reversed order
    std::vector<std::uint32_t> rev(n);
    for (std::size_t i = 0; i < n; ++i) rev[i] = static_cast<std::uint32_t>(n - 1 - i);
    ps.permute(rev);
    EXPECT_TRUE(follows_id(ps));
    // the solver sorts the particles every step and must carry the field
    Solver s(c.solver, ps, static_cast<int>(c.body_names().size()));
    s.step();
    s.step();
    EXPECT_TRUE(follows_id(s.particles()));
    // checkpoint round trip
    const std::string dir = (fs::temp_directory_path() / "debrisflow_fields").string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    Checkpoint k;
    k.particles = s.particles();
    write_checkpoint(dir + "/checkpoint.bin", k);
    const Checkpoint back = read_checkpoint(dir + "/checkpoint.bin");
    EXPECT_TRUE(follows_id(back.particles));
    EXPECT_EQ(back.particles.bytes(), s.particles().bytes());
    // snapshot: the field is an array of its own
    write_particles_vtp(dir + "/p.vtp", s.particles(), {});
    std::ifstream in(dir + "/p.vtp", std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("Name=\"tracer\""), std::string::npos);
    // appending a particle appends 0 to the field
    ParticleSet more = s.particles();
    more.add(0, 0, 0, 1, 1000, Kind::Fluid, 0);
    EXPECT_EQ(more.field("tracer")->size(), more.size());
    EXPECT_EQ(more.field("tracer")->back(), Real(0));
}

namespace {
// The file-size limit of this process (RLIMIT_FSIZE, SIGXFSZ ignored) for a scope: every write
// past it fails (EFBIG) as every write fails on a full disk (ENOSPC): the fault injected.
struct FileSizeLimit {
    rlimit old{};
    explicit FileSizeLimit(rlim_t bytes) {
        std::signal(SIGXFSZ, SIG_IGN);
        getrlimit(RLIMIT_FSIZE, &old);
        rlimit l = old;
        l.rlim_cur = bytes;
        setrlimit(RLIMIT_FSIZE, &l);
    }
    ~FileSizeLimit() { setrlimit(RLIMIT_FSIZE, &old); }
};

// The files under dir whose names hold ".tmp" or ".pub" (what a writer left behind).
std::vector<std::string> leftovers(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.find(".tmp") != std::string::npos || n.find(".pub") != std::string::npos) out.push_back(e.path().string());
    }
    return out;
}
}  // namespace

// Every writer on a full disk (a write limit of 1 KiB): a WriteError naming the file and the
// reason, no temporary file left, and what was under the name before is still there, whole.
TEST(FullDisk, EveryWriterFailsCleanlyAndKeepsThePreviousFile) {
    const std::string dir = (fs::temp_directory_path() / "debrisflow_full_disk_writers").string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    Raster r;
    r.nx = r.ny = 200;
    r.x0 = 600000;
    r.y0 = 5100200;
    r.dx = r.dy = 1;
    r.crs_wkt = crs_wkt_from("EPSG:32632", "test");
    r.z.resize(200 * 200);
    for (std::size_t i = 0; i < r.z.size(); ++i) r.z[i] = std::sin(0.001 * double(i * i % 7919));
    std::vector<std::pair<std::string, Polygon>> polys;
    for (int k = 0; k < 50; ++k) polys.emplace_back("p" + std::to_string(k), rectangle(600000 + k, 5100000, 600000.5 + k, 5100010));
    Series s{"sections", {"time_s", "q_m3s"}, {}};
    for (int k = 0; k < 2000; ++k) s.rows.push_back({0.1 * k, std::cos(0.1 * k)});
    ParticleSet ps;
    for (int k = 0; k < 2000; ++k) ps.add(0.01 * k, 0.5, std::sin(0.1 * k), 1.0, 1000.0, Kind::Fluid, 0);
    Checkpoint ck;
    ck.particles = ps;
    const std::string big(64 * 1024, 'x');

    const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> writers = {
        {"text.csv", [&](const std::string& p) { write_file_atomic(p, big); }},
        {"stream.csv", [&](const std::string& p) {
             AtomicTextFile f(p);
             for (int k = 0; k < 64; ++k) f.stream() << big.substr(0, 1024) << "\n";
             f.commit();
         }},
        {"map.tif", [&](const std::string& p) { write_map_geotiff(p, r, MapStyle{"test", "m", {}}); }},
        {"polygons.gpkg", [&](const std::string& p) { write_polygons(p, polys, r.crs_wkt, "test"); }},
        {"polygons.geojson", [&](const std::string& p) { write_polygons(p, polys, r.crs_wkt, "test"); }},
        {"run.h5", [&](const std::string& p) { write_run_hdf5(p, {s}, {{"depth", r}}, "{}"); }},
        {"particles.vtp", [&](const std::string& p) { write_particles_vtp(p, ps, {}); }},
        {"checkpoint.bin", [&](const std::string& p) { write_checkpoint(p, ck); }},
        {"chart.png", [&](const std::string& p) {
             Chart c;
             c.title = "test";
             c.curves.push_back(Curve{"q", s.column(0), s.column(1)});
             render_chart(p, c);
         }},
    };
    for (const auto& [name, write] : writers) {
        const std::string path = dir + "/" + name;
        write_file_atomic(path, "the previous version");
        try {
            const FileSizeLimit full(1024);
            write(path);
            ADD_FAILURE() << name << ": written past a 1 KiB limit";
        } catch (const WriteError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(path + ": cannot write (File too large"), std::string::npos) << name << ": " << m;
        } catch (const std::exception& e) {
            ADD_FAILURE() << name << ": not a WriteError: " << e.what();
        }
        EXPECT_EQ(test::read_file(path), "the previous version") << name;
        // and without the limit each writer does write
        write(path);
        EXPECT_GT(fs::file_size(path), 1024u) << name;
    }
    EXPECT_EQ(leftovers(dir), std::vector<std::string>{});
    fs::remove_all(dir);
}

// A run whose disk fills (write limits that stop it at the start, at its first snapshot of the
// boundary, at its first checkpoint) ends with a WriteError, leaves no temporary and no partial
// file, and once the space is back the same command with --resume gives the uninterrupted run's
// result, bit for bit.
TEST(FullDisk, ARunThatFillsTheDiskStopsCleanlyAndResumesToTheSameResult) {
    CaseDefinition c = load_case(test::sample("catchment/one_dam.toml"),
                                 {"numerics.dp=2.0", "output.end_time=1.0", "output.interval=0.5"});
    const fs::path tmp = fs::temp_directory_path();
    const std::string whole = (tmp / "debrisflow_full_whole").string();
    fs::remove_all(whole);
    ASSERT_TRUE(run_case(c, test::quiet(whole)).ok);
    const Checkpoint a = read_checkpoint(whole + "/checkpoint.bin");
    for (rlim_t limit : {100u * 1024, 1000u * 1024, 2000u * 1024}) {
        const std::string dir = (tmp / ("debrisflow_full_" + std::to_string(limit))).string();
        fs::remove_all(dir);
        try {
            const FileSizeLimit full(limit);
            run_case(c, test::quiet(dir));
            ADD_FAILURE() << limit << ": the run ended without a write error";
        } catch (const WriteError& e) {
            EXPECT_NE(std::string(e.what()).find("no partial file is left"), std::string::npos) << e.what();
        }
        EXPECT_EQ(leftovers(dir), std::vector<std::string>{}) << limit;
        for (const auto& e : fs::recursive_directory_iterator(dir))
            if (e.is_regular_file() && e.path().filename() != ".lock") {
                EXPECT_GT(fs::file_size(e.path()), 0u) << e.path();
            }
        const RunResult resumed = run_case(c, test::quiet(dir, true));
        ASSERT_TRUE(resumed.ok) << limit << ": " << resumed.error;
        expect_same_state(a, read_checkpoint(dir + "/checkpoint.bin"));
        const auto da = read_hdf5_dataset(whole + "/run.h5", "/maps/max_depth"), db = read_hdf5_dataset(dir + "/run.h5", "/maps/max_depth");
        ASSERT_EQ(da.size(), db.size());
        std::size_t wet = 0;
        for (std::size_t k = 0; k < da.size(); ++k) {
            wet += da[k] > 0;
            if (!(std::isnan(da[k]) && std::isnan(db[k]))) {  // NaN: dry in both
                ASSERT_EQ(da[k], db[k]) << "cell " << k;
            }
        }
        EXPECT_GT(wet, 10u);
        fs::remove_all(dir);
    }
}

// The GIS deliverables of a terrain run: results.gpkg with the inundation, the structures and
// the sections carrying the summary's figures as attributes and their styles in layer_styles; a
// QGIS style beside every map and layer; the snapshots carry the shift to map coordinates.
TEST(GisFiles, ResultsGeoPackageStylesAndTheSnapshotsMapOrigin) {
    const CaseDefinition c = load_case(test::sample("catchment/one_dam.toml"),
                                       {"numerics.dp=2.0", "output.end_time=4.0", "output.interval=2.0"});
    const std::string dir = (fs::temp_directory_path() / "debrisflow_gis_files").string();
    fs::remove_all(dir);
    ASSERT_TRUE(run_case(c, test::quiet(dir)).ok);
    const RunSummary sum = read_run_summary(dir + "/summary.json");
    const std::string wkt = c.terrain->dem.crs_wkt;
    // the sections: one line each with Qm and the volume of the summary
    const auto sections = read_features(dir + "/results.gpkg", wkt, "sections");
    ASSERT_EQ(sections.size(), sum.sections.size());
    for (const Feature& f : sections) {
        const auto s = std::find_if(sum.sections.begin(), sum.sections.end(), [&](const SectionSummary& x) { return x.name == f.attribute("name"); });
        ASSERT_NE(s, sum.sections.end()) << f.attribute("name");
        EXPECT_EQ(f.lines.size(), 1u);
        EXPECT_NEAR(std::stod(f.attribute("Qm_m3s")), s->peak_discharge_m3s, 1e-9 * (1 + s->peak_discharge_m3s));
        EXPECT_NEAR(std::stod(f.attribute("volume_m3")), s->volume_m3, 1e-9 * (1 + s->volume_m3));
    }
    // the structures: the dam's footprint with its peak force in kN
    const auto structures = read_features(dir + "/results.gpkg", wkt, "structures");
    ASSERT_EQ(structures.size(), c.terrain->built.size());
    for (const Feature& f : structures) {
        const StructureSummary* st = sum.structure(f.attribute("name"));
        ASSERT_TRUE(st) << f.attribute("name");
        ASSERT_EQ(f.polygons.size(), 1u);
        if (st->peak_force_N) {
            EXPECT_NEAR(std::stod(f.attribute("peak_force_kN")), *st->peak_force_N / 1000.0, 1e-9 * (1 + *st->peak_force_N));
        }
    }
    // the inundation regions add up to the inundated area (regions above the minimum area)
    double area = 0;
    for (const Feature& f : read_features(dir + "/results.gpkg", wkt, "inundation")) area += std::stod(f.attribute("area_m2"));
    ASSERT_TRUE(sum.inundated_area_m2);
    EXPECT_GT(area, 0.0);
    EXPECT_LE(area, *sum.inundated_area_m2 * (1 + 1e-9));
    // a style beside every map and layer, of the right kind
    for (const auto& e : fs::directory_iterator(dir + "/maps"))
        if (e.path().extension() == ".tif") {
            const std::string qml = test::read_file(fs::path(e.path()).replace_extension(".qml").string());
            const bool classes = e.path().stem() == "intensity" || e.path().stem() == "inundation";
            EXPECT_NE(qml.find(classes ? "type=\"paletted\"" : "type=\"singlebandpseudocolor\""), std::string::npos) << e.path();
        }
    EXPECT_NE(test::read_file(qml_path(dir + "/" + kInundationPolygons)).find("SimpleFill"), std::string::npos);
    EXPECT_NE(test::read_file(dir + "/structures.qml").find("SimpleFill"), std::string::npos);
    EXPECT_NE(test::read_file(dir + "/terrain_edited.qml").find("singlebandpseudocolor"), std::string::npos);
    // run.h5: each map with its unit, nodata and georeferencing
    EXPECT_EQ(read_hdf5_string_attribute(dir + "/run.h5", "/maps/max_depth", "units"), "m");
    EXPECT_EQ(read_hdf5_string_attribute(dir + "/run.h5", "/maps/max_velocity", "units"), "m/s");
    EXPECT_NE(read_hdf5_string_attribute(dir + "/run.h5", "/maps/max_depth", "nodata").find("NaN"), std::string::npos);
    EXPECT_FALSE(read_hdf5_string_attribute(dir + "/run.h5", "/maps/max_depth", "crs_wkt").empty());
    // the snapshots' shift to map coordinates: the summary's origin
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    reader->SetFileName((dir + "/snapshots/particles_00001.vtp").c_str());
    reader->Update();
    vtkDataArray* o = reader->GetOutput()->GetFieldData()->GetArray("map_origin_m");
    ASSERT_TRUE(o);
    ASSERT_TRUE(sum.terrain);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(o->GetComponent(0, a), sum.terrain->origin_m[a]);
    // the terrain and the dam once, as a surface listed with every snapshot: a point per column
    // of the area of interest at its ground, raised to the crest where the dam stands
    const std::string pvd = test::read_file(dir + "/particles.pvd");
    EXPECT_NE(pvd.find("part=\"2\" file=\"snapshots/surface.vtp\""), std::string::npos) << pvd;
    auto surface = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    surface->SetFileName((dir + "/snapshots/surface.vtp").c_str());
    surface->Update();
    vtkPolyData* sf = surface->GetOutput();
    const ColumnGrid& cols = c.terrain->columns;
    ASSERT_EQ(static_cast<std::size_t>(sf->GetNumberOfPoints()), cols.active_columns());
    EXPECT_GT(sf->GetNumberOfPolys(), static_cast<vtkIdType>(cols.active_columns() / 2));
    vtkDataArray* elevation = sf->GetPointData()->GetArray("elevation_m");
    vtkDataArray* body = sf->GetPointData()->GetArray("body");
    ASSERT_TRUE(elevation && body && sf->GetFieldData()->GetArray("map_origin_m"));
    const BuiltStructure& dam = c.terrain->built.at(0);
    ASSERT_EQ(dam.type, "check_dam");
    double dam_top = -1e300;
    std::size_t on_ground = 0, on_dam = 0;
    vtkIdType k = 0;
    for (int b = 0; b < cols.nj; ++b)
        for (int a = 0; a < cols.ni; ++a) {
            if (!cols.inside(a, b)) continue;
            const double z = elevation->GetComponent(k, 0), ground = cols.ground[cols.index(a, b)];
            EXPECT_GE(z, ground - 1e-3);
            if (body->GetComponent(k, 0) == dam.body) {
                ++on_dam;
                dam_top = std::max(dam_top, z);
            } else {
                EXPECT_NEAR(z, ground, 1e-3);
                ++on_ground;
            }
            double x[3];
            sf->GetPoint(k, x);
            EXPECT_NEAR(x[2] + o->GetComponent(0, 2), z, 1e-2);
            ++k;
        }
    EXPECT_GT(on_dam, 0u);
    EXPECT_GT(on_ground, on_dam);
    EXPECT_NEAR(dam_top, dam.crest_elevation, cols.dp);  // its top particles lie within one spacing of the crest
    fs::remove_all(dir);
}

// A new run (not --resume) into the folder of an earlier one: the earlier run's results go, so
// the folder holds this run's only (the report of a case without structures drew the earlier
// case's Dam2 series, and the static boundary snapshot still had Dam2's particles); files of the
// user's stay. The catchment with Dam2 and the sections, then the same catchment bare.
TEST(Outputs, ANewRunIntoAnEarlierRunsFolderLeavesOnlyItsOwnResults) {
    const fs::path dir = fs::temp_directory_path() / "debrisflow_rerun_folder";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "notes.txt") << "the user's\n";
    fs::create_directories(dir / "report");
    std::ofstream(dir / "report" / "sketch.png") << "the user's too\n";  // no report.html: not `report`'s folder
    const std::vector<std::string> quick = {"numerics.dp=2.0", "output.end_time=0.5", "output.interval=0.25"};
    ASSERT_TRUE(run_case(load_case(test::sample("catchment/one_dam.toml"), quick), test::quiet(dir.string())).ok);
    ASSERT_TRUE(fs::exists(dir / "structures.csv"));
    ASSERT_TRUE(fs::exists(dir / "sections.csv"));
    const auto boundary_before = fs::file_size(dir / kStaticSnapshot);
    ASSERT_TRUE(fs::exists(dir / "snapshots/particles_00002.vtp"));
    // the bare catchment, snapshots every 0.5 s: one snapshot fewer than before
    std::vector<std::string> bare = quick;
    bare.back() = "output.interval=0.5";
    const CaseDefinition c = load_case(test::sample("catchment/no_structures.toml"), bare);
    ASSERT_TRUE(run_case(c, test::quiet(dir.string())).ok);
    EXPECT_FALSE(fs::exists(dir / "structures.csv"));  // the bare case has no bodies to load
    EXPECT_EQ(fs::exists(dir / "sections.csv"), !c.monitors.sections.empty());
    EXPECT_FALSE(fs::exists(dir / "snapshots/particles_00002.vtp"));
    EXPECT_LT(fs::file_size(dir / kStaticSnapshot), boundary_before);  // without Dam2
    EXPECT_TRUE(fs::exists(dir / "notes.txt"));
    EXPECT_TRUE(fs::exists(dir / "report" / "sketch.png"));
    EXPECT_EQ(read_run_summary((dir / kSummaryFile).string()).case_name, "catchment_no_structures");
}

namespace {
// The catchment's one-dam case at dp = 2 m without snapshots, run to end_time into a fresh
// temporary folder `name`: its summary.
RunSummary one_dam_at_dp2(const std::string& name, double end_time) {
    const fs::path dir = fs::temp_directory_path() / name;
    fs::remove_all(dir);
    std::ostringstream end;
    end << "output.end_time=" << end_time;
    const CaseDefinition c = load_case(test::sample("catchment/one_dam.toml"), {"numerics.dp=2.0", end.str(), "output.snapshots=false"});
    EXPECT_TRUE(run_case(c, test::quiet(dir.string())).ok);
    return read_run_summary((dir / kSummaryFile).string());
}
}  // namespace

// A run that ends while the front loads its dam (the catchment's Dam2, hit from 11.0 s at dp =
// 2 m): the filtered peak force counts the last samples over what of the 1 s window fits, and
// the run warns that the event was cut short. It read 0 N at t = 0.503 s, and so did the face
// pressure and every formula's ratio.
TEST(Outputs, ARunEndingDuringAnImpactKeepsItsFilteredPeakAndWarns) {
    const RunSummary s = one_dam_at_dp2("debrisflow_cut_impact", 11.1);
    const StructureSummary* dam = s.structure("Dam2");
    ASSERT_TRUE(dam);
    ASSERT_TRUE(dam->design && dam->peak_force_N);
    EXPECT_GT(*dam->peak_force_N, 1e6);  // the impact began before the end (tens of MN)
    EXPECT_GT(dam->design->filtered_peak_force_N, 0.1 * *dam->peak_force_N);
    EXPECT_LE(dam->design->filtered_peak_force_N, *dam->peak_force_N);
    EXPECT_GT(dam->design->time_of_filtered_peak_s, 10.6);  // within the last half window
    EXPECT_GT(dam->design->face_pressure_Pa, 0.0);
    const bool warned = std::any_of(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
        return w.find("check dam 'Dam2', the force on its face: its largest value came within half the 1 s filter window of "
                      "the end of the run") != std::string::npos;
    });
    EXPECT_TRUE(warned);
}

// A summary.json edited by hand (or another program's) is refused naming the file and the key:
// the library's "type must be number, but is string" named neither, and a status of "bogus"
// was reported as such.
TEST(Outputs, AnEditedSummaryIsRefusedNamingTheFileAndKey) {
    const fs::path dir = fs::temp_directory_path() / "debrisflow_edited_summary";
    fs::create_directories(dir);
    const std::string path = (dir / "summary.json").string();
    const auto refusal = [&](const std::string& text) {
        std::ofstream(path) << text;
        try {
            read_run_summary(path);
        } catch (const std::runtime_error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::string m = refusal(R"({"status": "completed", "simulated_time_s": "3.0"})");
    EXPECT_NE(m.find(path + ": not a run summary this program can read: key 'simulated_time_s': expected a number, got \"3.0\""),
              std::string::npos) << m;
    m = refusal(R"({"status": "bogus"})");
    EXPECT_NE(m.find("key 'status': expected \"completed\", \"interrupted\" or \"unstable\", got \"bogus\""), std::string::npos) << m;
    EXPECT_EQ(refusal(R"({"status": "completed", "simulated_time_s": 3.0})"), "");
    fs::remove_all(dir);
}

// The volume balance of a terrain run closes: the deposit in the area, what fell beyond the
// area's edge and is still falling (outside_area_kg) and what was removed (outflow_mass_kg) make
// up the release. At 14 s at dp = 2 m, 24 of the catchment's 375 particles are past the edge;
// they were neither counted nor in the maps, and their kernel reached back into the edge cells
// (the deposit read 2904 m3 of 3000, the outflow 0).
TEST(Outputs, TheVolumeBalanceOfATerrainRunCloses) {
    const RunSummary s = one_dam_at_dp2("debrisflow_balance", 14.0);
    ASSERT_TRUE(s.outside_area_kg && s.outflow_mass_kg && s.deposit_volume_m3 && s.release_volume_m3);
    EXPECT_GT(*s.outside_area_kg, 0.0);  // some debris is past the edge at 14 s
    const double rho0 = 2000.0, particle = 8.0;  // one_dam.toml's [material] rho0; dp^3 [m3]
    const double accounted = *s.deposit_volume_m3 + (*s.outside_area_kg + *s.outflow_mass_kg) / rho0;
    EXPECT_NEAR(accounted, *s.release_volume_m3, 0.5 * particle)
        << "deposit " << *s.deposit_volume_m3 << " m3, outside " << *s.outside_area_kg / rho0 << " m3, removed "
        << *s.outflow_mass_kg / rho0 << " m3";
}

// A pressure sensor larger than the face it sits on (100 m2 at mid-height of Dam2, whose face
// is 129 m2 wide and 8 m high) covers only part of its area with face particles: the run says
// so (its reading is the mean over the part on the face; no word before).
TEST(Outputs, ASensorReachingOffItsFaceWarns) {
    const fs::path dir = fs::temp_directory_path() / "debrisflow_sensor_off_face";
    fs::remove_all(dir);
    std::string text = test::read_file(test::sample("catchment/one_dam.toml"));
    const std::string p4 = "name = \"P4m\"\npoint = [600327.5, 5100150.0, 1071.5]\n";
    ASSERT_NE(text.find(p4), std::string::npos);
    text.replace(text.find(p4), p4.size(), p4 + "area = 100.0\n");
    const CaseDefinition c = parse_case(text, test::sample("catchment/one_dam.toml"),
                                        {"numerics.dp=2.0", "output.end_time=0.5", "output.snapshots=false"});
    ASSERT_TRUE(run_case(c, test::quiet(dir.string())).ok);
    const RunSummary s = read_run_summary((dir / kSummaryFile).string());
    const StructureSummary* dam = s.structure("Dam2");
    ASSERT_TRUE(dam);
    const auto sensor = std::find_if(dam->pressure_points.begin(), dam->pressure_points.end(),
                                     [](const PressurePointSummary& p) { return p.name == "P4m"; });
    ASSERT_NE(sensor, dam->pressure_points.end());
    ASSERT_TRUE(sensor->covered_area_m2);
    EXPECT_LT(*sensor->covered_area_m2, 50.0);
    EXPECT_TRUE(std::any_of(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
        return w.find("pressure sensor 'P4m' on 'Dam2': its face particles cover") != std::string::npos &&
               w.find("of its 100 m2: the rest reaches off the face") != std::string::npos;
    }));
}
