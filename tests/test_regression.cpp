// Stored regression (in the spirit of the model codes' example regressions): the sample
// scenario one_dam.toml at a coarse dp = 2 m for 25 s of flow, its key figures (volumes past the
// sections, peak discharges, Dam2's peak force and retained volume, inundated area, deposit
// volume, run-out) compared with tests/regression/one_dam_dp2.json, so a change that moves the
// results shows.
//
// The figures are stored per SIMD width (4, 8, 16 lanes): the width changes the summation order
// of the pair loops, and at this resolution that alone moves the figures by up to 15% (the
// spread is itself a measure of the run's numerical noise; docs/verification.md). A build runs
// deterministically (any thread count), so within one width the tolerances only allow for
// rounding: 1% of the value, at least one particle's volume (8 m3) or two map cells (8 m2).
//
// After a change that is meant to move the results, rewrite the stored figures of this width:
//   DEBRISFLOW_WRITE_REGRESSION=1 build/tests/test_regression
// (and of the other widths from builds with -DDEBRISFLOW_ARCH_FLAGS=-march=x86-64-v2 / -v3),
// and say in the commit why they moved. The 16-lane figures need an AVX-512 machine: a build
// whose RealV is std::experimental::fixed_size_simd<float, 16> on an AVX2 machine did not
// reproduce them (tried 2026-12-18; docs/performance.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "debrisflow/core/simd.hpp"
#include "debrisflow/core/atomic_file.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "test_support.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {

const std::string kStored = std::string(DEBRISFLOW_TESTS) + "/regression/one_dam_dp2.json";

std::map<std::string, double> key_figures(const RunSummary& s) {
    std::map<std::string, double> f;
    for (const auto& sec : s.sections) {
        f[sec.name + "_volume_m3"] = sec.volume_m3;
        f[sec.name + "_Qm_m3s"] = sec.peak_discharge_m3s;
    }
    const StructureSummary* dam = s.structure("Dam2");
    if (dam && dam->peak_force_N) f["Dam2_peak_force_N"] = *dam->peak_force_N;
    if (dam && dam->retained_volume_m3) f["Dam2_retained_m3"] = *dam->retained_volume_m3;
    if (s.inundated_area_m2) f["inundated_area_m2"] = *s.inundated_area_m2;
    if (s.deposit_volume_m3) f["deposit_volume_m3"] = *s.deposit_volume_m3;
    if (s.runout_m) f["runout_m"] = *s.runout_m;
    return f;
}

double tolerance(const std::string& name, double value) {
    double floor = 0.0;
    if (name.find("volume_m3") != std::string::npos || name.find("retained_m3") != std::string::npos) floor = 8.0;
    if (name.find("area_m2") != std::string::npos) floor = 8.0;
    if (name.find("Qm_m3s") != std::string::npos) floor = 8.0 / 0.5;  // one particle in one sampling interval
    if (name == "runout_m") floor = 2.0;                              // one particle spacing
    return std::max(0.01 * std::abs(value), floor);
}

}  // namespace

TEST(Regression, OneDamAtDp2MatchesTheStoredFigures) {
    CaseDefinition c = load_case(test::sample("catchment/one_dam.toml"),
                                 {"numerics.dp=2.0", "output.end_time=25.0", "output.snapshots=false"});
    const std::string out = (fs::temp_directory_path() / "debrisflow_regression_one_dam").string();
    fs::remove_all(out);
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_TRUE(r.ok) << r.error;
    const RunSummary summary = read_run_summary(out + "/summary.json");
    const auto now = key_figures(summary);
    // at dp = 2 m the front rams Dam2 near Mach 1: the run says its loads come out low
    std::printf("largest Mach %.2f; the loads warned of: %s\n", summary.max_mach, test::warned_of_loads(summary) ? "yes" : "no");
    EXPECT_GT(summary.max_mach, kLoadMachWarning);
    EXPECT_TRUE(test::warned_of_loads(summary));
    // ... and that Dam2's design figures rest on an approach flow fewer than 4 particles deep
    const auto& dam = *std::find_if(summary.structures.begin(), summary.structures.end(), [](const auto& e) { return e.name == "Dam2"; });
    ASSERT_TRUE(dam.design.has_value());
    const bool shallow = dam.design->approach.depth_m < 4 * 2.0;
    const bool warned = std::any_of(summary.warnings.begin(), summary.warnings.end(), [](const std::string& w) {
        return w.find("check dam 'Dam2': its design figures rest on an approach flow") != std::string::npos;
    });
    std::printf("Dam2's approach %.2f m deep (%.2f particles); warned: %s\n", dam.design->approach.depth_m,
                dam.design->approach.depth_m / 2.0, warned ? "yes" : "no");
    EXPECT_EQ(warned, shallow);
    // the largest density deviation's place is in map coordinates: within the catchment's few
    // hundred metres of the frame's origin (the solver's coordinates start at 0)
    ASSERT_TRUE(summary.largest_density_deviation && summary.terrain);
    for (int k = 0; k < 2; ++k) {
        EXPECT_GT(summary.largest_density_deviation->where[k], summary.terrain->origin_m[k] - 10.0) << k;
        EXPECT_LT(summary.largest_density_deviation->where[k], summary.terrain->origin_m[k] + 2000.0) << k;
    }
    const std::string width = std::to_string(simd::kLanes);

    nlohmann::json stored;
    if (std::ifstream in(kStored); in) stored = nlohmann::json::parse(in);
    if (std::getenv("DEBRISFLOW_WRITE_REGRESSION")) {
        stored["case"] = "data-samples/catchment/one_dam.toml, numerics.dp = 2.0, output.end_time = 25.0";
        stored["figures"][width] = now;
        write_file_atomic(kStored, stored.dump(2) + "\n");
        GTEST_SKIP() << "wrote the figures of the " << width << "-lane build into " << kStored;
    }
    ASSERT_TRUE(stored.contains("figures") && stored["figures"].contains(width))
        << kStored << " has no figures for " << width << "-lane builds (see the header of this test)";
    const auto ref = stored["figures"][width].get<std::map<std::string, double>>();
    EXPECT_EQ(now.size(), ref.size());
    for (const auto& [name, v] : ref) {
        ASSERT_TRUE(now.count(name)) << name << " is no longer reported";
        std::printf("%-22s %14.6g stored %14.6g (tolerance %.3g)\n", name.c_str(), now.at(name), v, tolerance(name, v));
        EXPECT_NEAR(now.at(name), v, tolerance(name, v)) << name;
    }
}
