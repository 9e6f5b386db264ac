// Scenario matrices (issue 5): all-subsets naming, parsing and its errors, the comparison
// arithmetic on synthetic results, resuming an interrupted matrix, and the C0..C7 flume end to
// end at a tiny resolution, one writer per folder and groups that end with their matrix.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "debrisflow/reporting/report.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/scenarios/exit_codes.hpp"
#include "debrisflow/scenarios/folder_lock.hpp"
#include "debrisflow/scenarios/matrix.hpp"
#include "debrisflow/scenarios/matrix_run.hpp"
#include "test_support.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {

std::string temp_dir(const std::string& name) {
    const fs::path p = fs::temp_directory_path() / ("debrisflow_" + name);
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name;
    std::ofstream(p) << text;
    return p;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

}  // namespace

TEST(Matrix, AllSubsetsAreNamedAndOrderedAsInTheModel) {
    const auto g = subset_groups({"Dam1", "Dam2", "Dam3"}, "G");
    const std::vector<std::string> labels{"none",      "Dam1",      "Dam2",      "Dam3",
                                          "Dam1+Dam2", "Dam1+Dam3", "Dam2+Dam3", "Dam1+Dam2+Dam3"};
    ASSERT_EQ(g.size(), 8u);
    for (std::size_t k = 0; k < 8; ++k) {
        EXPECT_EQ(g[k].name, "G" + std::to_string(k));
        EXPECT_EQ(g[k].label, labels[k]);
    }
    EXPECT_EQ(g[5].structures, (std::vector<std::string>{"Dam1", "Dam3"}));
    const auto four = subset_groups({"A", "B", "C", "D"}, "S");
    ASSERT_EQ(four.size(), 16u);
    for (std::size_t k = 1; k < four.size(); ++k) EXPECT_LE(four[k - 1].structures.size(), four[k].structures.size());
    EXPECT_EQ(four[15].label, "A+B+C+D");
}

TEST(Matrix, ParsingAndErrorsNameTheFileAndKey) {
    const std::string dir = temp_dir("matrix_parse");
    const std::string base = test::sample("catchment/all_structures.toml");
    auto matrix = [&](const std::string& body) { return write(dir, "m.toml", "[matrix]\nbase = \"" + base + "\"\n" + body); };
    const auto m = load_matrix(matrix("[subsets]\ncandidates = [\"Dam1\", \"Dam2\", \"Dam3\"]\n"), {}, false);
    EXPECT_EQ(m.kind, "subsets");
    EXPECT_EQ(m.groups.size(), 8u);
    EXPECT_EQ(m.baseline, "G0");
    const auto s = load_matrix(matrix("[sweep]\nkey = \"material.phi_deg\"\nvalues = [18, 20.5]\n"), {}, false);
    ASSERT_EQ(s.groups.size(), 2u);
    EXPECT_EQ(s.groups[1].name, "phi_deg_20.5");
    EXPECT_EQ(s.groups[1].overrides, (std::vector<std::string>{"material.phi_deg=20.5"}));
    // floats named by their shortest text (not 0.80000000000000004), integral ones with ".0"
    const auto d = load_matrix(matrix("[sweep]\nkey = \"numerics.dp\"\nvalues = [1.0, 0.8, 0.65]\n"), {}, false);
    ASSERT_EQ(d.groups.size(), 3u);
    EXPECT_EQ(d.groups[0].name, "dp_1.0");
    EXPECT_EQ(d.groups[1].name, "dp_0.8");
    EXPECT_EQ(d.groups[2].overrides, (std::vector<std::string>{"numerics.dp=0.65"}));
    const auto e = load_matrix(matrix("[[group]]\nname = \"C0\"\n[[group]]\nname = \"C1\"\nstructures = [\"Dam2\"]\n"), {}, false);
    EXPECT_EQ(e.optional, (std::vector<std::string>{"Dam2"}));

    EXPECT_NE(error_of([&] { load_matrix(matrix("[subsets]\ncandidates = [\"Dam1\"]\n[sweep]\nkey = \"a.b\"\nvalues = [1]\n")); })
                  .find("exactly one of"), std::string::npos);
    EXPECT_NE(error_of([&] { load_matrix(matrix("[subsets]\ncandidates = [\"Dam1\"]\ncolour = 1\n")); }).find("subsets.colour"),
              std::string::npos);
    EXPECT_NE(error_of([&] { load_matrix(matrix("[subsets]\ncandidates = [\"Dam1\"]\n[extra]\n")); }).find("unknown key 'extra'"),
              std::string::npos);
    EXPECT_NE(error_of([&] { load_matrix(matrix("baseline = \"G9\"\n[subsets]\ncandidates = [\"Dam1\"]\n")); })
                  .find("matrix.baseline"), std::string::npos);
    EXPECT_NE(error_of([&] { load_matrix(matrix("[[group]]\nname = \"C0\"\n[[group]]\nname = \"C0\"\n")); }).find("used twice"),
              std::string::npos);
    EXPECT_NE(error_of([&] { load_matrix(matrix("[[group]]\nname = \"a/b\"\n")); }).find("names a folder"), std::string::npos);
    EXPECT_NE(error_of([&] { load_matrix(write(dir, "n.toml", "[matrix]\nbase = \"missing.toml\"\n[subsets]\ncandidates = [\"A\"]\n")); })
                  .find("matrix.base"), std::string::npos);
    // a scenario given as the matrix file: named as a scenario, not as one with unknown keys
    const std::string scen = error_of([&] { load_matrix(base); });
    EXPECT_NE(scen.find(base + ": is a scenario (case) file, not a matrix file"), std::string::npos) << scen;
    // a matrix given as the base (here: the file itself): named as a matrix, not as a scenario
    // without the structures the matrix names
    const std::string self = write(dir, "self.toml", "[matrix]\nbase = \"self.toml\"\n[subsets]\ncandidates = [\"A\"]\n");
    const std::string selfmsg = error_of([&] { load_matrix(self); });
    EXPECT_NE(selfmsg.find("key 'matrix.base': expected a scenario (case) file; "), std::string::npos) << selfmsg;
    EXPECT_NE(selfmsg.find("self.toml is a matrix file (it has a [matrix] table)"), std::string::npos) << selfmsg;
    // a sweep that repeats a value is named as such (not as a group name used twice)
    const std::string twice = error_of([&] { load_matrix(matrix("[sweep]\nkey = \"numerics.dp\"\nvalues = [2.0, 2.0]\n"), {}, false); });
    EXPECT_NE(twice.find("key 'sweep.values': expected distinct values for numerics.dp; 2.0 comes twice"), std::string::npos) << twice;
    const std::string hidden =
        error_of([&] { load_matrix(matrix("[sweep]\nkey = \"numerics.dp\"\nvalues = [2.0, 4.0]\n"), {"numerics.dp=2.5"}, false); });
    EXPECT_NE(hidden.find("key 'sweep.key': expected a key no --set or matrix set also gives: 'numerics.dp=2.5' would be overridden"),
              std::string::npos) << hidden;
    const std::string same = error_of([&] { load_matrix(matrix("[sweep]\nkey = \"numerics.dp\"\nvalues = [2, 2.0]\n"), {}, false); });
    EXPECT_NE(same.find("2 and 2.0 are the same number"), std::string::npos) << same;
    // a group naming a structure twice, or setting a key twice (the second won silently)
    const std::string dup = error_of([&] { load_matrix(matrix("[[group]]\nname = \"A\"\nstructures = [\"Dam1\", \"Dam1\"]\n"), {}, false); });
    EXPECT_NE(dup.find("key 'group[0].structures': expected distinct names, \"Dam1\" appears twice"), std::string::npos) << dup;
    const std::string keys = error_of([&] {
        load_matrix(matrix("[[group]]\nname = \"A\"\nset = [\"numerics.dp=2.0\", \"numerics.dp=4.0\"]\n"), {}, false);
    });
    EXPECT_NE(keys.find("key 'group[0].set': expected each key once; 'numerics.dp' is set twice"), std::string::npos) << keys;
    // a matrix's own set names itself as an override, not as the command line's --set
    const std::string set = error_of([&] { load_matrix(matrix("set = [\"numerics.dp\"]\n[subsets]\ncandidates = [\"Dam1\"]\n")); });
    EXPECT_NE(set.find("override 'numerics.dp' (--set, or a matrix's set or sweep): expected table.key=value"), std::string::npos) << set;
    // a candidate the scenario does not have: named with the group, checked at load
    const std::string err = error_of([&] {
        load_matrix(matrix("[subsets]\ncandidates = [\"Dam1\", \"Dam9\"]\n"), {"numerics.dp=4.0"});
    });
    EXPECT_NE(err.find("'Dam9'"), std::string::npos) << err;
    EXPECT_NE(err.find("in group G0"), std::string::npos) << err;  // the first group that leaves it out
    // a structure every [[group]] names, which the scenario lacks: an error naming it and the group
    const std::string every = error_of([&] {
        load_matrix(matrix("[[group]]\nname = \"C1\"\nstructures = [\"Dam9\"]\n"), {"numerics.dp=4.0"});
    });
    EXPECT_NE(every.find("'Dam9'"), std::string::npos) << every;
    EXPECT_NE(every.find("group 'C1'"), std::string::npos) << every;
    EXPECT_NE(every.find("Dam1"), std::string::npos) << every;  // what the scenario does define
    // a ranking column no group will have: refused before anything runs
    const std::string rk = error_of([&] {
        load_matrix(matrix("rank_by = [\"S9_Qm_m3s\"]\n[subsets]\ncandidates = [\"Dam1\"]\n"), {"numerics.dp=4.0"});
    });
    EXPECT_NE(rk.find("matrix.rank_by"), std::string::npos) << rk;
    EXPECT_NE(rk.find("S3_Qm_m3s"), std::string::npos) << rk;  // the known columns are listed
    EXPECT_NO_THROW(load_matrix(matrix("rank_by = [\"-Dam1_retained_m3\"]\n[subsets]\ncandidates = [\"Dam1\"]\n"), {"numerics.dp=4.0"}));
    // a bad value in the scenario of one group
    const std::string bad = error_of([&] { load_matrix(matrix("[sweep]\nkey = \"material.phi_deg\"\nvalues = [20, 95]\n"), {"numerics.dp=4.0"}); });
    EXPECT_NE(bad.find("material.phi_deg"), std::string::npos) << bad;
    EXPECT_NE(bad.find("phi_deg_95"), std::string::npos) << bad;
}

// Every bundled matrix loads with every group's scenario checked (files, keys, structures on the
// DEM), and the demo's and the torrent study's groups are the ones their docs name.
TEST(Matrix, BundledMatricesLoadWithEveryGroupChecked) {
    for (const char* f : {"torrent/dams_G0-G7.toml", "torrent/convergence_one_dam.toml", "catchment/dams_G0-G7.toml",
                          "catchment/convergence_one_dam.toml", "flume/flume_C0-C7.toml"})
        EXPECT_NO_THROW(load_matrix(test::sample(f))) << f;
    const MatrixDefinition demo = load_matrix(test::sample("torrent/dams_G0-G7.toml"));
    EXPECT_EQ(demo.groups.size(), 8u);
    const MatrixDefinition study = load_matrix(test::sample("torrent/convergence_one_dam.toml"));
    std::vector<std::string> names;
    for (const auto& g : study.groups) names.push_back(g.name);
    EXPECT_EQ(names, (std::vector<std::string>{"dp_1.0", "dp_0.8", "dp_0.65", "dp_0.5"}));
}

TEST(Matrix, GroupScenariosKeepOnlyTheirStructures) {
    const std::string dir = temp_dir("matrix_groups");
    const auto m = load_matrix(write(dir, "m.toml", "[matrix]\nbase = \"" + test::sample("catchment/all_structures.toml") +
                                                        "\"\n[subsets]\ncandidates = [\"Dam1\", \"Dam2\", \"Dam3\"]\n"),
                               {"numerics.dp=4.0"}, false);
    const CaseDefinition g5 = group_case(m, m.groups[5]);  // Dam1 + Dam3
    std::vector<std::string> names;
    for (const auto& b : g5.terrain->built) names.push_back(b.name);
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"Basin", "Dam1", "Dam3", "Platform"}));
    EXPECT_EQ(group_case(m, m.groups[0]).terrain->built.size(), 2u);  // platform and basin only
}

TEST(Matrix, ComparisonArithmeticOnSyntheticResults) {
    MatrixDefinition m;
    m.source = "synthetic";
    m.name = "synthetic";
    m.kind = "subsets";
    m.groups = subset_groups({"Dam1"}, "G");  // G0 none, G1 Dam1
    m.groups.push_back({"G2", {}, {}, "other"});
    m.baseline = "G0";
    auto summary = [](double qm1, double qm2, double t02, double zone, double force, bool dam) {
        RunSummary s;
        s.status = "completed";
        SectionSummary s1, s2;
        s1.name = "S1";
        s1.peak_discharge_m3s = qm1;
        s1.arrival_time_s = 5.0;
        s1.volume_m3 = 100.0;
        s2.name = "S2";
        s2.peak_discharge_m3s = qm2;
        s2.arrival_time_s = t02;
        s2.volume_m3 = 80.0;
        s.sections = {s1, s2};
        s.inundated_area_m2 = 1000.0 + zone;
        s.protected_zone = ProtectedZoneSummary{"Village", zone, {}};
        s.runout_m = 300.0;
        if (dam) {
            StructureSummary d;
            d.name = "Dam1";
            d.type = "check_dam";
            d.peak_force_N = force;
            d.peak_pressure_Pa = force / 100;
            d.time_of_peak_s = 3.0;
            d.retained_volume_m3 = 40.0;
            s.structures.push_back(d);
        }
        return s;
    };
    const std::vector<RunSummary> sums{summary(90, 80, 20, 500, 0, false), summary(90, 60, 26, 200, 5e6, true),
                                       summary(95, 60, 21, 200, 0, false)};
    const Comparison c = compare_groups(m, sums);
    const auto& rows = c.rows;
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_NEAR(*rows[1].value("S2_Qm_m3s"), 60.0, 1e-12);
    EXPECT_NEAR(*rows[1].change.at("S2_Qm_m3s"), -20.0, 1e-12);
    EXPECT_NEAR(*rows[1].change_pct.at("S2_Qm_m3s"), -25.0, 1e-12);
    EXPECT_NEAR(*rows[1].change.at("S2_t0_s"), 6.0, 1e-12);
    EXPECT_NEAR(*rows[1].value("Dam1_peak_force_N"), 5e6, 1e-6);
    EXPECT_FALSE(rows[0].value("Dam1_peak_force_N"));  // G0 has no Dam1
    EXPECT_FALSE(rows[1].change.at("Dam1_peak_force_N"));
    EXPECT_NEAR(*rows[1].value("Dam1_retained_m3"), 40.0, 1e-12);
    // default ranking: the protected zone's inundated area, then Qm at the last section (S2):
    // G1 and G2 tie on the zone (200) and on Qm S2 (60): their order stays; G0 last
    EXPECT_EQ(c.ranking, (std::vector<std::string>{"G1", "G2", "G0"}));
    EXPECT_EQ(rows[0].rank, 3u);
    // a user ranking: the peak discharge at S1, larger first
    MatrixDefinition m2 = m;
    m2.rank = {{"S1_Qm_m3s", true}};
    EXPECT_EQ(compare_groups(m2, sums).ranking[0], "G2");
    m2.rank = {{"no_such_column", false}};
    EXPECT_NE(error_of([&] { compare_groups(m2, sums); }).find("no_such_column"), std::string::npos);
    // the CSV has a header and a row per group
    const std::string csv = comparison_csv(c);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
    EXPECT_NE(csv.find(",pct_S2_Qm_m3s"), std::string::npos);
    // ties: at dp = 1 m (h = 1.73 m, 0.5 s sampling) an area is resolved to pi (2h)^2 = 37.6 m2
    // and a discharge to one particle per interval, 2 m3/s: 200 vs 230 m2 of the village with
    // Qm 60 vs 61 m3/s is a tie (one rank for both); 200 vs 260 m2 is not
    auto at_dp1 = [&](double zone, double qm2) {
        RunSummary r = summary(90, qm2, 20, zone, 0, false);
        r.dp_m = 1.0;
        r.smoothing_length_m = 1.73;
        r.monitor_interval_s = 0.5;
        return r;
    };
    const Comparison tied = compare_groups(m, {at_dp1(500, 80), at_dp1(200, 60), at_dp1(230, 61)});
    EXPECT_NEAR(tied.tie_tolerance.at("protected_zone_inundated_area_m2"), M_PI * 4 * 1.73 * 1.73, 1e-9);
    EXPECT_NEAR(tied.tie_tolerance.at("S2_Qm_m3s"), 2.0, 1e-12);
    EXPECT_EQ(tied.rows[1].rank, 1u);
    EXPECT_EQ(tied.rows[2].rank, 1u);
    EXPECT_EQ(tied.rows[0].rank, 3u);
    const Comparison apart = compare_groups(m, {at_dp1(500, 80), at_dp1(200, 60), at_dp1(260, 61)});
    EXPECT_EQ(apart.rows[1].rank, 1u);
    EXPECT_EQ(apart.rows[2].rank, 2u);
    // the JSON mapping round-trips
    const Comparison back = nlohmann::json(c).get<Comparison>();
    EXPECT_EQ(back.ranking, c.ranking);
    EXPECT_EQ(back.columns, c.columns);
    EXPECT_NEAR(*back.rows[1].change.at("S2_Qm_m3s"), -20.0, 1e-12);
    EXPECT_EQ(nlohmann::json(tied).get<Comparison>().tie_tolerance, tied.tie_tolerance);
    // a group that went unstable is not ranked (rank 0, not in the ranking, no figures, an empty
    // rank in the CSV), however good the figures of where it stopped: here the best zone area
    std::vector<RunSummary> failed = sums;
    failed[2] = summary(95, 10, 21, 0, 0, false);
    failed[2].status = "unstable";
    const Comparison f = compare_groups(m, failed);
    EXPECT_EQ(f.ranking, (std::vector<std::string>{"G1", "G0"}));
    EXPECT_EQ(f.rows[2].rank, 0u);
    EXPECT_EQ(f.rows[2].status, "unstable");
    EXPECT_FALSE(f.rows[2].value("S2_Qm_m3s").has_value());
    EXPECT_FALSE(f.rows[2].change.at("S2_Qm_m3s").has_value());
    EXPECT_NE(comparison_csv(f).find("\n,G2,"), std::string::npos) << comparison_csv(f);
}

// A resolution study on synthetic results (groups given out of dp order): the figures sorted from
// the coarsest dp to the finest, the change between the two finest against hand-computed values,
// the 10% tolerance, and the figure's resolution (one monitor interval for a time) as a second
// way to converge.
TEST(Matrix, ResolutionStudyOnSyntheticResults) {
    MatrixDefinition m;
    m.source = "synthetic";
    m.name = "synthetic";
    m.kind = "sweep";
    m.groups = {{"dp_2", {}, {}, "numerics.dp = 2"}, {"dp_1", {}, {}, "numerics.dp = 1"}, {"dp_1.5", {}, {}, "numerics.dp = 1.5"}};
    m.baseline = "dp_2";
    auto summary = [](double dp, double qm, double t0_s1, double t0_s2, double area) {
        RunSummary s;
        s.status = "completed";
        s.dp_m = dp;
        s.smoothing_length_m = 1.73 * dp;
        s.monitor_interval_s = 0.5;
        SectionSummary s1, s2;
        s1.name = "S1";
        s1.peak_discharge_m3s = qm;
        s1.arrival_time_s = t0_s1;
        s1.volume_m3 = 100.0;
        s2.name = "S2";
        s2.peak_discharge_m3s = qm / 2;
        s2.arrival_time_s = t0_s2;
        s2.volume_m3 = 0.0;
        s.sections = {s1, s2};
        s.inundated_area_m2 = area;
        return s;
    };
    const std::vector<RunSummary> sums{summary(2.0, 100, 10, 2.0, 5000), summary(1.0, 84, 13, 2.5, 2000),
                                       summary(1.5, 90, 11, 2.0, 3000)};
    const Comparison c = compare_groups(m, sums);
    const std::optional<Convergence> found = convergence_study(c, {2.0, 1.0, 1.5}, {3.46, 1.73, 2.595}, {0.5, 0.5, 0.5});
    ASSERT_TRUE(found);
    const Convergence& study = *found;
    EXPECT_EQ(study.groups, (std::vector<std::string>{"dp_2", "dp_1.5", "dp_1"}));
    auto row = [&](const std::string& col) -> const ConvergenceRow& {
        for (const auto& r : study.rows)
            if (r.column == col) return r;
        throw std::runtime_error("no row " + col);
    };
    // Qm at S1: 90 -> 84, -6.67%: within 10%
    EXPECT_NEAR(*row("S1_Qm_m3s").values[1], 90.0, 1e-12);
    EXPECT_NEAR(*row("S1_Qm_m3s").change_pct, -100.0 * 6.0 / 90.0, 1e-9);
    EXPECT_TRUE(row("S1_Qm_m3s").converged);
    // t0 at S1: 11 -> 13 s, +18% and 4 intervals: not converged
    EXPECT_NEAR(*row("S1_t0_s").change_pct, 100.0 * 2.0 / 11.0, 1e-9);
    EXPECT_FALSE(row("S1_t0_s").converged);
    // t0 at S2: 2.0 -> 2.5 s, +25% but one interval (the resolution): converged
    EXPECT_NEAR(*row("S2_t0_s").change_pct, 25.0, 1e-9);
    EXPECT_TRUE(row("S2_t0_s").converged);
    // the inundated area: 3000 -> 2000 m2, -33%: not converged; a volume 0 at both: converged, no %
    EXPECT_FALSE(row("inundated_area_m2").converged);
    EXPECT_FALSE(row("S2_volume_m3").change_pct);
    EXPECT_TRUE(row("S2_volume_m3").converged);
    // a figure no run has (the run-out: not in these summaries) is n/a, not counted, not listed
    EXPECT_FALSE(row("runout_m").measured);
    EXPECT_LT(study.measured(), study.rows.size());
    const auto off = study.not_converged();
    EXPECT_EQ(std::find(off.begin(), off.end(), "runout_m"), off.end());
    EXPECT_NE(std::find(off.begin(), off.end(), "S1_t0_s"), off.end());
    EXPECT_NE(std::find(off.begin(), off.end(), "inundated_area_m2"), off.end());
    EXPECT_EQ(std::find(off.begin(), off.end(), "S1_Qm_m3s"), off.end());
    // the CSV: the groups' dp first, then a row per figure
    const std::string csv = convergence_csv(study);
    EXPECT_NE(csv.find("figure,dp_2,dp_1.5,dp_1,change_pct_finest,converged\ndp_m,2,1.5,1,,\n"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\nS1_Qm_m3s,100,90,84,-6.6666667,yes\n"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\ninundated_area_m2,5000,3000,2000,-33.333333,no\n"), std::string::npos) << csv;
    EXPECT_NE(csv.find("\nrunout_m,,,,,n/a\n"), std::string::npos) << csv;
    // the matrix report shows the study, the figures that have not converged marked
    const std::string dir = (fs::temp_directory_path() / "debrisflow_resolution_report").string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ifstream in(write_matrix_report(dir, c, &study));
    const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(html.find("<h2>Convergence with dp</h2>"), std::string::npos);
    EXPECT_NE(html.find("<td>inundated_area_m2</td>"), std::string::npos);
    EXPECT_NE(html.find("class=\"warn\">no"), std::string::npos);
    EXPECT_EQ(html.find("<td>runout_m</td>"), std::string::npos);  // n/a: left out
    // measured: Qm, t0 and volume at S1 and S2 and the inundated area (7); not converged: S1 t0
    // and the area
    EXPECT_EQ(study.headline(), "5 of 7 figures within 10% (or the figure's resolution) between dp = 1.5 and 1 m");
    // two runs at one dp are no resolution study; a dp missing for a run is a caller's error
    EXPECT_FALSE(convergence_study(c, {2.0, 1.0, 1.0}, {3.46, 1.73, 1.73}, {0.5, 0.5, 0.5}));
    EXPECT_THROW(convergence_study(c, {2.0, 1.0}, {3.46, 1.73}, {0.5, 0.5}), std::invalid_argument);
}

namespace {

// Three quick groups (the uniform periodic flow at three sound speeds) for the runner tests.
std::string quick_matrix(const std::string& dir) {
    write(dir, "flow.toml", test::uniform_flow_case(1.0, 0.6));
    return write(dir, "m.toml", "[matrix]\nname = \"quick\"\nbase = \"flow.toml\"\n[sweep]\nkey = \"sound.speed\"\nvalues = [20.0, 25.0, 30.0]\n");
}

MatrixRunOptions runner(const std::string& out, const std::atomic<bool>* stop = nullptr) {
    MatrixRunOptions o;
    o.out_dir = out;
    o.jobs = 1;
    o.threads = 1;
    o.executable = DEBRISFLOW_EXE;
    o.progress = false;
    o.stop = stop;
    return o;
}

// The comparison rows without what legitimately differs between two runs (nothing should).
nlohmann::json comparable(const std::string& out) {
    nlohmann::json c = read_json(out + "/comparison.json");
    return c["rows"];
}

}  // namespace

TEST(Matrix, OverallEtaFallsAsTheGroupsRun) {
    // 8 groups of T = 100 s on 2 jobs take 400 s: at every moment the ETA is what is left of
    // that, and it falls as the groups run (it grew before: elapsed / finished x waiting)
    const double T = 100;
    const std::vector<double> none;
    std::optional<double> last;
    for (int pair = 0; pair < 4; ++pair) {
        std::vector<double> finished(static_cast<std::size_t>(2 * pair), T);
        for (double t = 5; t < T; t += 5) {
            const auto eta = matrix_eta({{t, T - t}, {t, T - t}}, static_cast<std::size_t>(6 - 2 * pair), finished, 2);
            ASSERT_TRUE(eta.has_value());
            const double left = 400 - (pair * T + t);
            EXPECT_NEAR(*eta, left, 1e-9) << "pair " << pair << ", t = " << t;
            if (last) {
                EXPECT_LT(*eta, *last);
            }
            last = eta;
        }
    }
    // one job: the work in sequence; the longest running group bounds it from below
    EXPECT_NEAR(*matrix_eta({{10, 90}}, 3, none, 1), 90 + 3 * 100, 1e-9);
    EXPECT_NEAR(*matrix_eta({{10, 500}, {10, 10}}, 0, none, 2), 500, 1e-9);
    EXPECT_FALSE(matrix_eta({}, 4, none, 2).has_value());  // nothing known yet
}

TEST(Matrix, AnInterruptedMatrixResumesToTheSameComparison) {
    const std::string dir = temp_dir("matrix_resume");
    const MatrixDefinition m = load_matrix(quick_matrix(dir));
    const std::string whole = dir + "/whole", parts = dir + "/parts";
    ASSERT_EQ(run_matrix(m, runner(whole)), 0);
    // stop once the second group has written its first checkpoint
    std::atomic<bool> stop{false};
    std::thread stopper([&] {
        const fs::path ck = fs::path(parts) / m.groups[1].name / "checkpoint.bin";
        for (int k = 0; k < 6000 && !fs::exists(ck); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        stop = true;
    });
    const int first = run_matrix(m, runner(parts, &stop));
    stopper.join();
    ASSERT_EQ(first, 130);
    EXPECT_EQ(group_status(parts + "/" + m.groups[0].name), "completed");
    EXPECT_NE(group_status(parts + "/" + m.groups[1].name), "completed");
    EXPECT_FALSE(fs::exists(parts + "/comparison.json"));
    ASSERT_EQ(run_matrix(m, runner(parts)), 0);
    const nlohmann::json a = comparable(whole), b = comparable(parts);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        for (const auto& [key, v] : a[k].items()) {
            if (!v.is_number()) {
                EXPECT_EQ(v, b[k][key]) << key;
                continue;
            }
            EXPECT_NEAR(v.get<double>(), b[k][key].get<double>(), 1e-9 * (1 + std::abs(v.get<double>()))) << key;
        }
    // collecting again from the folders gives the same table
    collect_matrix(parts);
    EXPECT_EQ(comparable(parts), b);
    // the cluster script names every group
    const std::string script = emit_slurm(m, dir + "/cluster", DEBRISFLOW_EXE, 4);
    std::ifstream in(script);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("--array=0-2"), std::string::npos);
    EXPECT_NE(text.find("speed_30"), std::string::npos);
}

// `matrix --collect` ranks a group only on its own run: a folder holding a run of another case
// (copied in by hand) is refused as `matrix` refuses it (it was ranked as the group), and a
// group whose folder is gone is listed as not completed (the command exits 3 on it) instead of
// failing on the files it lacks.
TEST(Matrix, CollectRefusesAnotherCasesRunAndListsUnfinishedGroups) {
    const std::string dir = temp_dir("matrix_collect_foreign");
    const MatrixDefinition m = load_matrix(quick_matrix(dir));
    const std::string out = dir + "/out";
    ASSERT_EQ(run_matrix(m, runner(out)), 0);
    std::vector<std::string> unfinished;
    collect_matrix(out, &unfinished);
    EXPECT_TRUE(unfinished.empty());
    const std::string group = out + "/" + m.groups[1].name;
    fs::remove_all(group);
    const CaseDefinition other = parse_case(test::uniform_flow_case(1.0, 0.7), dir + "/other.toml");
    ASSERT_TRUE(run_case(other, test::quiet(group)).ok);
    const std::string refused = error_of([&] { collect_matrix(out); });
    EXPECT_NE(refused.find("group '" + m.groups[1].name + "' holds a run of other inputs than the matrix gave it"), std::string::npos)
        << refused;
    fs::remove_all(group);
    EXPECT_NO_THROW(collect_matrix(out, &unfinished));
    ASSERT_EQ(unfinished.size(), 1u);
    EXPECT_EQ(unfinished[0], m.groups[1].name + " (missing)");
    const std::string cli = dir + "/collect.log";
    const int status = std::system((std::string(DEBRISFLOW_EXE) + " matrix --collect " + out + " > " + cli + " 2>&1").c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3) << test::read_file(cli);
    EXPECT_NE(test::read_file(cli).find("groups not completed (not ranked): " + m.groups[1].name + " (missing)"), std::string::npos)
        << test::read_file(cli);
}

// A completed group counts only for the inputs it ran on: after the base case changes, running
// the matrix into the same folder is refused, naming the group and the way out (its results
// would be ranked as the new scenario's); a comment added to the base is no change, and with
// the base restored the groups count again.
TEST(Matrix, CompletedGroupsOfChangedInputsAreRefusedNotReused) {
    const std::string dir = temp_dir("matrix_stale");
    const MatrixDefinition m = load_matrix(quick_matrix(dir));
    const std::string out = dir + "/out";
    ASSERT_EQ(run_matrix(m, runner(out)), 0);
    const std::string base = test::uniform_flow_case(1.0, 0.6);
    write(dir, "flow.toml", base + "\n# a comment: not an input\n");
    EXPECT_EQ(run_matrix(load_matrix(dir + "/m.toml"), runner(out)), 0);
    write(dir, "flow.toml", test::uniform_flow_case(1.0, 0.7));
    const std::string refused = error_of([&] { run_matrix(load_matrix(dir + "/m.toml"), runner(out)); });
    EXPECT_NE(refused.find("group '" + m.groups[0].name + "'"), std::string::npos) << refused;
    EXPECT_NE(refused.find("other inputs"), std::string::npos) << refused;
    EXPECT_NE(refused.find("another --out"), std::string::npos) << refused;
    write(dir, "flow.toml", base);
    EXPECT_EQ(run_matrix(load_matrix(dir + "/m.toml"), runner(out)), 0);
}

TEST(Matrix, GroupsEndWithTheirMatrixAndEachFolderHasOneWriter) {
    const std::string dir = temp_dir("matrix_orphans");
    const std::string mfile = quick_matrix(dir), out = dir + "/out";
    // a matrix process of its own (3000 s of flow per group: it is still running when killed)
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        execl(DEBRISFLOW_EXE, DEBRISFLOW_EXE, "matrix", mfile.c_str(), "--out", out.c_str(), "--jobs", "1", "--threads", "1",
              "--set", "output.end_time=3000.0", "--quiet", static_cast<char*>(nullptr));
        _exit(127);
    }
    const fs::path group = fs::path(out) / "speed_20.0";
    for (int k = 0; k < 3000 && !fs::exists(group / "progress.json"); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_TRUE(fs::exists(group / "progress.json")) << "the first group did not start";
    // one writer: the matrix folder and the group folder are held, the messages name the holder
    const std::string matrix_held = error_of([&] { FolderLock l(out, kMatrixLockFile, "the matrix folder"); });
    EXPECT_NE(matrix_held.find("pid " + std::to_string(pid)), std::string::npos) << matrix_held;
    const std::string group_held = error_of([&] { FolderLock l(group.string(), kRunLockFile, "the run folder"); });
    EXPECT_NE(group_held.find("being written by another process"), std::string::npos) << group_held;
    // kill -9 of the matrix: its group ends too (SIGTERM: a checkpoint, then exit), releasing its folder
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    bool released = false;
    for (int k = 0; k < 300 && !released; ++k) {
        try {
            FolderLock l(group.string(), kRunLockFile, "the run folder");
            released = true;
        } catch (const std::runtime_error&) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
    }
    EXPECT_TRUE(released) << "the group process outlived its matrix by 30 s";
    EXPECT_TRUE(fs::exists(group / "checkpoint.bin"));  // it stopped as an interrupted run does
    EXPECT_NE(group_status(group.string()), "completed");
}

// Every warning of a run's summary.json is on its console too (those of the monitors' summary,
// a section too shallow or one particle's depth on the maps, were in the file only).
TEST(CommandLine, ARunPrintsEveryWarningItsSummaryHolds) {
    const std::string dir = temp_dir("cli_warnings"), out = dir + "/run", log = dir + "/run.log";
    const int status = std::system((std::string(DEBRISFLOW_EXE) + " run " + test::sample("catchment/one_dam.toml") + " --out " + out +
                                    " --threads 2 --set numerics.dp=2.0 --set output.end_time=12.0 --set output.snapshots=false > " +
                                    log + " 2>&1").c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << test::read_file(log);
    const std::string console = test::read_file(log);
    const RunSummary j = read_run_summary(out + "/summary.json");
    ASSERT_GE(j.warnings.size(), 3u);  // at dp = 2 m: the shallow sections and release, the maps, Mach
    for (const std::string& w : j.warnings) EXPECT_NE(console.find(w), std::string::npos) << w;
    // resumed with an earlier end: nothing to run, and it says so
    const int again = std::system((std::string(DEBRISFLOW_EXE) + " run " + test::sample("catchment/one_dam.toml") + " --out " + out +
                                   " --resume --threads 2 --set numerics.dp=2.0 --set output.end_time=6.0 --set output.snapshots=false > " +
                                   log + " 2>&1").c_str());
    ASSERT_TRUE(WIFEXITED(again) && WEXITSTATUS(again) == 0) << test::read_file(log);
    EXPECT_NE(test::read_file(log).find("at or past output.end_time = 6 s: nothing is run"), std::string::npos) << test::read_file(log);
}

// A hang-up (the terminal or the ssh session closing) stops a run as Ctrl-C does: a checkpoint,
// an "interrupted" summary, exit 130, no temporary file left; it resumes.
TEST(CommandLine, AHangUpStopsARunWithACheckpoint) {
    const std::string dir = temp_dir("run_hangup");
    const std::string case_file = write(dir, "flow.toml", test::uniform_flow_case(1.0, 3000.0)), out = dir + "/out";
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        execl(DEBRISFLOW_EXE, DEBRISFLOW_EXE, "run", case_file.c_str(), "--out", out.c_str(), "--threads", "1", "--quiet",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    struct Reap {  // a failed assertion below leaves no run behind
        pid_t pid;
        ~Reap() {
            if (pid > 0 && waitpid(pid, nullptr, WNOHANG) == 0) kill(pid, SIGKILL), waitpid(pid, nullptr, 0);
        }
    } reap{pid};
    const fs::path series = fs::path(out) / "timeseries.csv.tmp";  // the run loop writes it from its first step
    for (int k = 0; k < 3000 && !fs::exists(series); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_TRUE(fs::exists(series)) << "the run did not start";
    kill(pid, SIGHUP);
    int status = 0;
    waitpid(pid, &status, 0);
    reap.pid = -1;
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_TRUE(fs::exists(fs::path(out) / "checkpoint.bin"));
    EXPECT_EQ(group_status(out), "interrupted");
    EXPECT_EQ(read_run_summary(out + "/summary.json").status, "interrupted");
    for (const auto& e : fs::recursive_directory_iterator(out)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

// A Ctrl-C during the set-up (while the case is loaded, before the first step) ends the run
// with a message and exit 130, and writes nothing (it was killed without a word). The signal is
// raised while blocked, before the program starts, so it is pending when `run` catches the
// stop signals: no race with the set-up's length.
TEST(CommandLine, ACtrlCDuringTheSetUpSaysSoAndWritesNothing) {
    const std::string dir = temp_dir("run_setup_stop");
    const std::string case_file = write(dir, "flow.toml", test::uniform_flow_case(1.0, 3000.0)), out = dir + "/out",
                      log = dir + "/run.log";
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 2);
        sigset_t mask;
        sigemptyset(&mask);
        sigaddset(&mask, SIGINT);
        sigprocmask(SIG_BLOCK, &mask, nullptr);
        raise(SIGINT);  // pending across exec
        execl(DEBRISFLOW_EXE, DEBRISFLOW_EXE, "run", case_file.c_str(), "--out", out.c_str(), "--threads", "1", "--quiet",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const std::string said = test::read_file(log);
    EXPECT_NE(said.find("stopped during the set-up, before the first step: nothing was written to " + out), std::string::npos)
        << said;
    EXPECT_FALSE(fs::exists(out));
}

// A matrix on a scenario with an inflow hydrograph and a further surge: the groups keep them
// (only the structures change) and run like any scenario, their inflow entering in every group.
TEST(Matrix, AcceptsScenariosWithInflowsAndSurges) {
    const std::string dir = temp_dir("matrix_inflow");
    std::string base = test::read_file(test::sample("catchment/hydrograph.toml"));
    for (const char* f : {"catchment.tif", "aoi.geojson", "dams.geojson", "sections.geojson", "village.geojson", "hydrograph.csv"}) {
        const std::string from = std::string("\"") + f + "\"", to = "\"" + test::sample(std::string("catchment/") + f) + "\"";
        for (auto at = base.find(from); at != std::string::npos; at = base.find(from, at + to.size())) base.replace(at, from.size(), to);
    }
    base += "\n[[surge]]\nname = \"late\"\nstart = 3.0\ndepth = 4.0\n"
            "polygon = [[600050.0, 5100140.0], [600070.0, 5100140.0], [600070.0, 5100160.0], [600050.0, 5100160.0]]\n";
    write(dir, "base.toml", base);
    const MatrixDefinition m = load_matrix(write(dir, "m.toml", "[matrix]\nbase = \"base.toml\"\n[subsets]\ncandidates = [\"Dam2\"]\n"),
                                           {"numerics.dp=2.0", "output.end_time=15.0", "output.snapshots=false",
                                            "output.stop_at_rest=false"},
                                           false);
    ASSERT_EQ(m.groups.size(), 2u);
    for (const auto& g : m.groups) {
        const CaseDefinition c = group_case(m, g);
        EXPECT_EQ(c.terrain->inflows.size(), 1u) << g.name;
        EXPECT_EQ(c.terrain->surges.size(), 1u) << g.name;
    }
    const std::string out = dir + "/out";
    MatrixRunOptions o = runner(out);
    o.jobs = 2;
    ASSERT_EQ(run_matrix(m, o), 0);
    for (const auto& g : m.groups) {
        const RunSummary j = read_run_summary(out + "/" + g.name + "/summary.json");
        ASSERT_EQ(j.inflows.size(), 1u) << g.name;
        EXPECT_GT(j.inflows[0].particles, 0u) << g.name;  // by 15 s: 337 m3 of the hydrograph, 42 particles at dp = 2 m
        ASSERT_EQ(j.surges.size(), 2u) << g.name;
        EXPECT_TRUE(j.surges[1].started) << g.name;
        ASSERT_TRUE(j.mass_error) << g.name;
        EXPECT_LT(std::abs(*j.mass_error), 1e-6) << g.name;
    }
    EXPECT_TRUE(fs::exists(out + "/comparison.csv"));
}

TEST(Matrix, FlumeC0toC7RunsEndToEnd) {
    const std::string out = temp_dir("flume_matrix");
    const MatrixDefinition m = load_matrix(test::sample("flume/flume_C0-C7.toml"),
                                           {"numerics.dp=0.025", "output.end_time=2.5", "output.snapshots=false"});
    ASSERT_EQ(m.groups.size(), 8u);
    MatrixRunOptions o = runner(out);
    o.jobs = 2;
    ASSERT_EQ(run_matrix(m, o), 0);
    const nlohmann::json c = read_json(out + "/comparison.json");
    ASSERT_EQ(c["rows"].size(), 8u);
    for (const auto& r : c["rows"]) {
        EXPECT_EQ(r["status"], "completed") << r["group"];
        EXPECT_LT(std::abs(r["mass_error"].get<double>()), 1e-9) << r["group"];
    }
    EXPECT_TRUE(fs::exists(out + "/comparison.csv"));
    EXPECT_TRUE(fs::exists(out + "/report/matrix.html"));
    EXPECT_TRUE(fs::exists(out + "/differences/C3_minus_C0_deposit_depth.tif"));
    // the report's table of what each group's figures rest on: a row per group with its run's
    // steps and the bulk's density deviation (summary.json's 99th percentile, in %)
    const std::string html = test::read_file(out + "/report/matrix.html");
    const std::size_t table = html.find("What the figures rest on");
    ASSERT_NE(table, std::string::npos);
    // the thresholds the table marks, as the runs warn at them (docs/case-file.md [sound])
    EXPECT_NE(html.find("the runs warn above 0.3 and 3%, and above Mach 0.1 where the flow pushed on a structure", table),
              std::string::npos);
    for (const auto& r : c["rows"]) {
        const std::string g = r["group"].get<std::string>();
        const RunSummary j = read_run_summary(out + "/" + g + "/summary.json");
        const std::size_t row = html.find("<tr><td>" + g + "</td>", table);
        ASSERT_NE(row, std::string::npos) << g;
        const std::string line = html.substr(row, html.find("</tr>", row) - row);
        ASSERT_TRUE(j.max_density_deviation_p99) << g;
        char p99[32];
        std::snprintf(p99, sizeof p99, "%.2f%%", 100 * *j.max_density_deviation_p99);
        EXPECT_NE(line.find("<td>" + std::to_string(j.steps) + "</td>"), std::string::npos) << line;
        EXPECT_NE(line.find(p99), std::string::npos) << p99 << " in " << line;
        EXPECT_GT(*j.max_density_deviation_p99, 0.0) << g;
    }
}

// The command line's exit codes and one-line messages for a full disk, a case above the
// memory limit, a bad --max-memory and a scenario given to `matrix` (exit_codes.hpp).
TEST(CommandLine, ExitCodesForAFullDiskTheMemoryLimitAndMisplacedFiles) {
    const std::string dir = temp_dir("cli_exit_codes");
    const std::string one_dam = test::sample("catchment/one_dam.toml");
    auto run = [&](const std::string& args, std::string& output) {
        const std::string log = dir + "/out.log";
        const int status = std::system(("trap '' XFSZ; " + args + " > " + log + " 2>&1").c_str());
        output = test::read_file(log);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status;
    };
    const std::string exe = DEBRISFLOW_EXE;
    std::string out;
    // a disk that fills (here a 100 KiB file-size limit) at the first large file
    EXPECT_EQ(run("ulimit -f 100; " + exe + " run " + one_dam + " --out " + dir + "/full --quiet --set numerics.dp=2.0 "
                  "--set output.end_time=0.5", out), exit_code::kWriteFailed) << out;
    EXPECT_NE(out.find("cannot write (File too large"), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;  // one line, no library error stack
    // a case above --max-memory
    EXPECT_EQ(run(exe + " check " + one_dam + " --set numerics.dp=0.2 --max-memory 64M", out), exit_code::kError) << out;
    EXPECT_NE(out.find("key 'numerics.dp': at dp = 0.2 m"), std::string::npos) << out;
    EXPECT_NE(out.find("above the limit of 64 MiB"), std::string::npos) << out;
    EXPECT_EQ(run(exe + " check " + one_dam + " --max-memory 12X", out), exit_code::kUsage) << out;
    // an empty --out, one that is a link to nowhere, a checkpoint that is a folder: named
    EXPECT_EQ(run(exe + " run " + one_dam + " --out '' --set numerics.dp=2.0", out), exit_code::kError) << out;
    EXPECT_NE(out.find("--out: an empty path"), std::string::npos) << out;
    fs::remove(dir + "/link");
    fs::create_symlink(dir + "/nowhere", dir + "/link");
    EXPECT_EQ(run(exe + " run " + one_dam + " --out " + dir + "/link --set numerics.dp=2.0", out), exit_code::kError) << out;
    EXPECT_NE(out.find("a symbolic link to " + dir + "/nowhere, which does not exist"), std::string::npos) << out;
    fs::create_directories(dir + "/ck/checkpoint.bin");
    EXPECT_NE(run(exe + " run " + one_dam + " --out " + dir + "/ck --resume --set numerics.dp=2.0", out), 0) << out;
    EXPECT_NE(out.find("checkpoint.bin: a folder, not a checkpoint file"), std::string::npos) << out;
    // options that cannot go together are refused, not ignored; --collect names a missing folder
    const std::string demo = test::sample("catchment/dams_G0-G7.toml");
    EXPECT_EQ(run(exe + " matrix " + demo + " --collect " + dir, out), exit_code::kUsage) << out;
    EXPECT_NE(out.find("excludes"), std::string::npos) << out;
    EXPECT_EQ(run(exe + " matrix " + demo + " --out " + dir + "/slurm --group G0 --emit-slurm", out), exit_code::kUsage) << out;
    EXPECT_EQ(run(exe + " matrix --collect " + dir + "/no_such_folder", out), exit_code::kUsage) << out;
    EXPECT_NE(out.find("Directory does not exist"), std::string::npos) << out;
    // a scenario given to matrix
    EXPECT_EQ(run(exe + " matrix " + one_dam + " --out " + dir + "/m", out), exit_code::kError) << out;
    EXPECT_NE(out.find("is a scenario (case) file, not a matrix file"), std::string::npos) << out;
    // terrain synth: a name that is not a GeoTIFF's, a geographic CRS (the cells are metres), a
    // cell that would make 2.5e9 cells, a folder that does not exist (exit 4 names it, not a full disk)
    EXPECT_EQ(run(exe + " terrain synth --out " + dir + "/t.asc", out), exit_code::kError) << out;
    EXPECT_NE(out.find("terrain synth writes a GeoTIFF; give a .tif file name"), std::string::npos) << out;
    EXPECT_EQ(run(exe + " terrain synth --out " + dir + "/t.tif --crs EPSG:4326", out), exit_code::kError) << out;
    EXPECT_NE(out.find("crs = EPSG:4326 is geographic (degrees)"), std::string::npos) << out;
    EXPECT_EQ(run(exe + " terrain synth --out " + dir + "/t.tif --cell 0.01", out), exit_code::kError) << out;
    EXPECT_NE(out.find("expected a cell of at least 0.0351 m"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir + "/t.tif"));
    EXPECT_EQ(run(exe + " terrain synth --out " + dir + "/no_such_folder/t.tif", out), exit_code::kWriteFailed) << out;
    EXPECT_NE(out.find("its folder does not exist"), std::string::npos) << out;
    // a matrix folder whose matrix.json is not the program's; bench with nothing to time
    fs::create_directories(dir + "/manifest");
    std::ofstream(dir + "/manifest/matrix.json") << "{}\n";
    EXPECT_EQ(run(exe + " matrix --collect " + dir + "/manifest", out), exit_code::kError) << out;
    EXPECT_NE(out.find("manifest/matrix.json: not a matrix folder's manifest this program can read"), std::string::npos) << out;
    EXPECT_EQ(run(exe + " bench --no-box --no-terrain", out), exit_code::kUsage) << out;
    // report on a folder a run is writing: refused, naming the holder (it reported the last run)
    {
        fs::create_directories(dir + "/busy");
        std::ofstream(dir + "/busy/summary.json") << "{\"status\": \"completed\"}\n";  // the last run's
        const FolderLock held(dir + "/busy", kRunLockFile, "the run folder");
        EXPECT_EQ(run(exe + " report " + dir + "/busy", out), exit_code::kError) << out;
        EXPECT_NE(out.find("the run folder is being written by another process (pid " + std::to_string(::getpid())), std::string::npos)
            << out;
    }
    fs::remove_all(dir);
}

namespace {
// Opens `html` in headless Chromium at the printable width of an A4 landscape page (297 mm less
// two 12 mm margins: 1032 px at 96 dpi) and returns what does not fit or load: "ok", or one line
// per image that did not load and per element reaching past the page.
std::string check_in_chromium(const std::string& html) {
    const char* browsers[] = {"/usr/bin/chromium-headless-shell", "/usr/bin/chromium"};
    std::string browser;
    for (const char* b : browsers)
        if (fs::exists(b)) browser = b;
    if (browser.empty()) return "no Chromium (scripts/install-deps.sh installs chromium-headless-shell)";
    std::string page = test::read_file(html);
    const std::string script = R"(<script>
window.addEventListener('load', () => {
  const bad = [], width = document.documentElement.clientWidth;
  document.querySelectorAll('img').forEach(i => { if (!i.complete || i.naturalWidth === 0) bad.push('image not loaded: ' + (i.getAttribute('src') || '').slice(0, 60)); });
  document.querySelectorAll('table, figure, img, pre, p, h1, h2, ul, div').forEach(e => {
    const r = e.getBoundingClientRect();
    if (r.right > width + 1) bad.push(e.tagName + ' reaches ' + Math.round(r.right) + ' px of ' + width + ': ' + e.textContent.slice(0, 50));
  });
  const d = document.createElement('pre'); d.id = 'layout-check'; d.textContent = bad.length ? bad.join('\n') : 'ok'; document.body.appendChild(d);
});
</script>)";
    const auto end = page.rfind("</body>");
    page.insert(end == std::string::npos ? page.size() : end, script);
    const std::string checked = (fs::path(html).parent_path() / "layout_check.html").string(), dom = checked + ".dom";
    std::ofstream(checked) << page;
    const std::string cmd = browser + " --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars --window-size=1032,1400 "
                            "--virtual-time-budget=10000 --dump-dom file://" + checked + " > " + dom + " 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) return "Chromium failed: " + cmd;
    const std::string out = test::read_file(dom);
    const auto a = out.find("<pre id=\"layout-check\">"), b = out.find("</pre>", a);
    if (a == std::string::npos || b == std::string::npos) return "no layout check in the page Chromium read";
    return out.substr(a + 23, b - a - 23);
}
}  // namespace

// Both reports fit an A4 landscape page and every figure loads, in headless Chromium: the
// matrix report of the catchment's G0-G7 (dp = 4 m, 3 s of flow: the layout, not the figures)
// and the run report of its group with every structure.
TEST(Reports, FitAnA4LandscapePageAndEveryFigureLoads) {
    const std::string dir = temp_dir("reports_print");
    const MatrixDefinition m = load_matrix(test::sample("catchment/dams_G0-G7.toml"),
                                           {"numerics.dp=4.0", "output.end_time=3.0", "output.interval=1.5"});
    MatrixRunOptions o = runner(dir);
    o.jobs = 2;
    ASSERT_EQ(run_matrix(m, o), 0);
    EXPECT_EQ(check_in_chromium(dir + "/report/matrix.html"), "ok");
    EXPECT_EQ(check_in_chromium(write_run_report(dir + "/G7")), "ok");
    fs::remove_all(dir);
}
