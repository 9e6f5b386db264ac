// Inflow hydrographs ([[inflow]], docs/case-file.md "Inflow hydrographs"): trapezoidal
// hydrographs into uniform channels (a plane with a trapezoidal channel cut in it, written as
// an ASCII grid here). The volume that enters is the hydrograph's integral to within one
// particle, and the volume through a section downstream is the same (mass is conserved and the
// channel stores little). The section's peak discharge is checked where the stream is resolved
// (4-7 particles deep at the inlet, dp = 0.1 m), filtered over 1 s; on the coarse channel
// (dp = 0.25 m) the stream is 1-2 particles deep and runs in pulses (docs/verification.md
// "Inflow hydrographs").
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "debrisflow/reporting/monitors.hpp"
#include "debrisflow/reporting/report.hpp"
#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/scenarios/checkpoint.hpp"
#include "debrisflow/scenarios/run_case.hpp"
#include "test_support.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {

constexpr double kX0 = 500000.0, kY0 = 4000000.0;

// A uniform channel along +x: a plane falling at `slope_deg`, a flat bed `bed` wide along its
// middle, banks rising at 45 degrees; an inlet across it at inlet_x, a section at section_x, a
// small release near the lower end (a terrain case needs one).
struct Channel {
    double dp, length, width, bed, slope_deg, inlet_x, section_x;
    double release_x, release_depth;  // release: 1 m x 1 m from release_x, centred across (depth 0: none)
    double depth;                     // the inflow's depth at its peak
    double margin;                    // the inlet and the section end this far from the sides
    double mu, u_max, end_time, headroom;
};
// The first channel: 32 m long at 15 degrees, bed 2 m wide, water at dp = 0.25 m (the stream
// 1-2 particles deep).
const Channel kCoarse{0.25, 32.0, 8.0, 2.0, 15.0, 3.0, 18.0, 28.0, 0.25, 0.5, 1.0, 0.01, 6.0, 16.0, 5.0};

std::string write_channel(const std::string& dir, const std::string& hydrograph, const Channel& ch = kCoarse) {
    const double cell = ch.dp, yc = 0.5 * ch.width;
    const int nx = static_cast<int>(std::lround(ch.length / cell)) + 1, ny = static_cast<int>(std::lround(ch.width / cell)) + 1;
    {
        std::ofstream o(dir + "/channel.asc");
        o.precision(10);
        o << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << kX0 - 0.5 * cell << "\nyllcorner " << kY0 - 0.5 * cell
          << "\ncellsize " << cell << "\n";
        for (int j = ny - 1; j >= 0; --j) {  // rows from the north
            const double y = j * cell;
            for (int i = 0; i < nx; ++i)
                o << 100.0 - i * cell * std::tan(ch.slope_deg * 3.14159265358979323846 / 180.0) +
                         std::max(0.0, std::abs(y - yc) - 0.5 * ch.bed)
                  << ' ';
            o << '\n';
        }
    }
    const double e = std::min(2 * ch.dp, 0.5 * ch.margin), rx = ch.release_x, m = ch.margin;
    std::ostringstream c;
    c.precision(10);
    c << "[case]\nname = \"channel\"\n[terrain]\ndem = \"channel.asc\"\ncrs = \"EPSG:32633\"\naoi = [" << kX0 + e << ", "
      << kY0 + e << ", " << kX0 + ch.length - e << ", " << kY0 + ch.width - e << "]\nheadroom = " << ch.headroom << "\n"
      ;
    if (ch.release_depth > 0)
        c << "[release]\npolygon = [[" << kX0 + rx << ", " << kY0 + yc - 0.5 << "], [" << kX0 + rx + 1 << ", " << kY0 + yc - 0.5
          << "], [" << kX0 + rx + 1 << ", " << kY0 + yc + 0.5 << "], [" << kX0 + rx << ", " << kY0 + yc + 0.5 << "]]\ndepth = "
          << ch.release_depth << "\n";
    c << "[[inflow]]\nname = \"torrent\"\nline = [[" << kX0 + ch.inlet_x << ", " << kY0 + m << "], [" << kX0 + ch.inlet_x
      << ", " << kY0 + ch.width - m << "]]\ndepth = " << ch.depth << "\n" << hydrograph << "\n"
      << "[[section]]\nname = \"X\"\nline = [[" << kX0 + ch.section_x << ", " << kY0 + m << "], [" << kX0 + ch.section_x
      << ", " << kY0 + ch.width - m << "]]\n"
      << "[monitors]\ninterval = 0.1\n"
      << "[material]\nrho0 = 1000.0\nrheology = \"newtonian\"\nmu = " << ch.mu << "\n"
      << "[sound]\nu_max = " << ch.u_max << "\n[numerics]\ndp = " << ch.dp << "\n"
      << "[output]\nend_time = " << ch.end_time << "\ninterval = 4.0\nsnapshots = false\n";
    std::ofstream(dir + "/channel.toml") << c.str();
    return dir + "/channel.toml";
}

// The message parse_case() refuses `text` with (as the case file `file`), or "" if it parses.
std::string parse_error(const std::string& text, const fs::path& file) {
    try {
        parse_case(text, file.string());
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Inflow, ATrapezoidalHydrographEntersAndPassesASectionDownstream) {
    // 0 -> 2.4 m3/s in 2 s, held 4 s, back to 0 in 2 s: 14.4 m3
    const double peak = 2.4, volume = 14.4;
    const fs::path dir = fs::temp_directory_path() / ("debrisflow_inflow_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const CaseDefinition c = load_case(write_channel(dir.string(), "hydrograph = [[0.0, 0.0], [2.0, 2.4], [6.0, 2.4], [8.0, 0.0]]"));
    ASSERT_EQ(c.terrain->inflows.size(), 1u);
    const Inflow& in = c.terrain->inflows[0];
    EXPECT_NEAR(in.volume(), volume, 1e-9);
    EXPECT_NEAR(in.downstream[0], 1.0, 1e-9);  // towards the lower ground
    const std::string out = (dir / "out").string();
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_TRUE(r.ok) << r.error;
    const RunSummary j = read_run_summary(out + "/summary.json");
    ASSERT_EQ(j.inflows.size(), 1u);
    const InflowSummary& g = j.inflows[0];
    std::printf("inflow: %zu slabs, %zu particles at %.3f m/s: %.3f m3 entered of the hydrograph's %.3f m3 (%+.2f%%)\n",
                g.slabs, g.particles, g.velocity_ms, g.injected_volume_m3, g.hydrograph_volume_m3,
                100 * (g.injected_volume_m3 / volume - 1));
    EXPECT_NEAR(g.hydrograph_volume_m3, volume, 1e-9);
    EXPECT_NEAR(g.injected_volume_m3, volume, 0.02 * volume);
    ASSERT_TRUE(j.injected_mass_kg && j.mass_error);
    EXPECT_NEAR(*j.injected_mass_kg, g.injected_volume_m3 * 1000.0, 1e-6 * volume * 1000.0);
    EXPECT_LT(std::abs(*j.mass_error), 1e-6);
    // the section 15 m downstream: the hydrograph's volume (the release's 0.25 m3 lies below it)
    ASSERT_EQ(j.sections.size(), 1u);
    const SectionSummary& x = j.sections[0];
    std::printf("inflow: at the section 15 m downstream Qm %.3f m3/s (hydrograph %.1f, %+.1f%%) at %.2f s, volume %.3f m3 "
                "(%+.1f%%), arrival %.2f s\n",
                x.peak_discharge_m3s, peak, 100 * (x.peak_discharge_m3s / peak - 1), x.time_of_peak_s, x.volume_m3,
                100 * (x.volume_m3 / volume - 1), x.arrival_time_s.value_or(-1));
    EXPECT_NEAR(x.volume_m3, volume, 0.10 * volume);
    EXPECT_GT(*x.arrival_time_s, 15.0 / 10.0);  // after the travel time (the stream is slower than 10 m/s)
    fs::remove_all(dir);
}

TEST(Inflow, AResolvedStreamCarriesTheHydrographsPeakToASectionDownstream) {
    // A viscous stream (Newtonian, 20 Pa s) 4-7 particles deep at the inlet: a channel 12 m
    // long at 10 degrees, bed 1 m wide, dp = 0.1 m; 0 -> 0.8 m3/s in 2 s, held 4 s, back to 0
    // by 8 s (4.8 m3), 0.4 m deep at the inlet (1.43 m/s). The section 5.5 m downstream
    // sees the hydrograph's plateau after the travel time: its discharge filtered over the
    // load-cell-like window of 1 s (docs/model.md §11), within 10% of the peak, and the volume
    // within 10% (the tolerances); Cs = 50 m/s keeps the Mach number below 0.15.
    const Channel ch{0.1, 12.0, 3.2, 1.0, 10.0, 1.5, 7.0, 10.6, 0.1, 0.4, 0.2, 20.0, 5.0, 14.0, 2.0};
    const double peak = 0.8, volume = 4.8;
    const fs::path dir = fs::temp_directory_path() / ("debrisflow_inflow_resolved_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const CaseDefinition c = load_case(write_channel(dir.string(), "hydrograph = [[0.0, 0.0], [2.0, 0.8], [6.0, 0.8], [8.0, 0.0]]", ch));
    const std::string out = (dir / "out").string();
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_TRUE(r.ok) << r.error;
    const RunSummary j = read_run_summary(out + "/summary.json");
    ASSERT_EQ(j.inflows.size(), 1u);
    const InflowSummary& g = j.inflows[0];
    EXPECT_NEAR(g.injected_volume_m3, volume, 0.02 * volume);
    ASSERT_EQ(j.sections.size(), 1u);
    const SectionSummary& x = j.sections[0];
    ASSERT_TRUE(x.filtered_peak_discharge_m3s && x.time_of_filtered_peak_s && x.arrival_time_s);
    std::printf("inflow (resolved): %.3f m3 entered (%+.2f%%); at the section 5.5 m downstream Qm filtered over %.1f s %.3f "
                "m3/s (hydrograph %.1f, %+.1f%%) at %.2f s, raw %.3f m3/s, volume %.3f m3 (%+.1f%%), arrival %.2f s, "
                "deepest %.2f m; max Mach %.3f, max |rho/rho0 - 1| %.3f\n",
                g.injected_volume_m3, 100 * (g.injected_volume_m3 / volume - 1), *x.discharge_window_s,
                *x.filtered_peak_discharge_m3s, peak, 100 * (*x.filtered_peak_discharge_m3s / peak - 1),
                *x.time_of_filtered_peak_s, x.peak_discharge_m3s, x.volume_m3, 100 * (x.volume_m3 / volume - 1),
                *x.arrival_time_s, x.max_flow_depth_m, j.max_mach, j.max_density_deviation);
    EXPECT_NEAR(*x.filtered_peak_discharge_m3s, peak, 0.10 * peak);
    EXPECT_NEAR(x.volume_m3, volume, 0.10 * volume);
    // after the travel time: the plateau (2-6 s at the inlet) reaches the section no sooner
    // than the stream's speed allows (5.5 m at most at 10 m/s) and before the inflow ends
    EXPECT_GT(*x.time_of_filtered_peak_s, 2.0 + 5.5 / 10.0);
    EXPECT_LT(*x.time_of_filtered_peak_s, 8.0 + 5.5 / 1.0);
    EXPECT_GT(*x.arrival_time_s, 5.5 / 10.0);
    ASSERT_TRUE(j.mass_error);
    EXPECT_LT(std::abs(*j.mass_error), 1e-6);
    fs::remove_all(dir);
}

TEST(Inflow, AnInterruptedInflowResumesBitIdentically) {
    // stopped before the hydrograph's peak, resumed step by step and to the end: the same state
    const fs::path dir = fs::temp_directory_path() / ("debrisflow_inflow_resume_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    CaseDefinition c = load_case(write_channel(dir.string(), "hydrograph = [[0.0, 0.0], [2.0, 2.4], [6.0, 2.4], [8.0, 0.0]]"));
    c.output.end_time = 3.0;
    c.output.interval = 0.5;
    const std::string whole = (dir / "whole").string(), parts = (dir / "parts").string();
    ASSERT_TRUE(run_case(c, test::quiet(whole)).ok);
    CaseDefinition early = c;
    early.output.end_time = 1.0;
    ASSERT_TRUE(run_case(early, test::quiet(parts)).ok);
    std::atomic<bool> stop{true};
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(run_case(c, test::quiet(parts, true, &stop)).interrupted);
    ASSERT_TRUE(run_case(c, test::quiet(parts, true)).ok);
    const Checkpoint a = read_checkpoint(whole + "/checkpoint.bin"), b = read_checkpoint(parts + "/checkpoint.bin");
    ASSERT_EQ(a.inflows, b.inflows);
    // particles in by 3 s: 95 of the 307 the hydrograph has delivered (4.8 m3); the inlet lags
    // while the thin stream clears its band (it catches up by the end: the test above)
    ASSERT_GT(a.inflows.at(1), 50.0);
    ASSERT_EQ(a.particles.size(), b.particles.size());
    for (std::size_t i = 0; i < a.particles.size(); ++i) {
        ASSERT_EQ(a.particles.id[i], b.particles.id[i]) << i;
        ASSERT_EQ(a.particles.x[i], b.particles.x[i]) << i;
        ASSERT_EQ(a.particles.vz[i], b.particles.vz[i]) << i;
        ASSERT_EQ(a.particles.rho[i], b.particles.rho[i]) << i;
    }
    EXPECT_EQ(read_run_summary(whole + "/summary.json").injected_mass_kg, read_run_summary(parts + "/summary.json").injected_mass_kg);
    fs::remove_all(dir);
}

TEST(Inflow, ACaseWithoutAReleaseStartsDryAndTheHydrographBringsTheDebris) {
    // no [release]: the run starts with no fluid; what the hydrograph delivers by 3 s enters
    // (to one slab), the mass balance holds, and the release volume is the inflow's; under both
    // integrators
    const fs::path dir = fs::temp_directory_path() / ("debrisflow_inflow_dry_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    Channel dry = kCoarse;
    dry.release_depth = 0;
    CaseDefinition c = load_case(write_channel(dir.string(), "hydrograph = [[0.0, 0.0], [2.0, 2.4], [6.0, 2.4], [8.0, 0.0]]", dry));
    EXPECT_EQ(c.terrain->plan.particles, 0u);
    c.output.end_time = 3.0;
    for (const Integrator integrator : test::kIntegrators) {
        SCOPED_TRACE(test::name(integrator));
        c.solver.numerics.integrator = integrator;
        const std::string out = (dir / "out").string();
        fs::remove_all(out);
        const RunResult r = run_case(c, test::quiet(out));
        ASSERT_TRUE(r.ok) << r.error;
        EXPECT_EQ(r.fluid_particles, 0u);
        const RunSummary j = read_run_summary(out + "/summary.json");
        ASSERT_EQ(j.inflows.size(), 1u);
        const double due = c.terrain->inflows[0].volume_until(3.0), slab = 2.4 * c.terrain->inflows[0].slab_interval_s(0.25);
        std::printf("inflow (no release, %s): %.3f m3 entered by 3 s of the %.3f m3 due\n", test::name(integrator).c_str(),
                    j.inflows[0].injected_volume_m3, due);
        EXPECT_NEAR(j.inflows[0].injected_volume_m3, due, slab + 0.25 * 0.25 * 0.25);
        ASSERT_TRUE(j.release_volume_m3 && j.mass_error);
        EXPECT_NEAR(*j.release_volume_m3, j.inflows[0].injected_volume_m3, 1e-9);
        EXPECT_LT(std::abs(*j.mass_error), 1e-6);
    }
    // neither a release nor an inflow nor a surge: the error says what is missing
    std::string text = test::read_file(write_channel(dir.string(), "hydrograph = [[0.0, 1.0], [2.0, 1.0]]", dry));
    text = text.substr(0, text.find("[[inflow]]")) + text.substr(text.find("[[section]]"));
    const std::string m = parse_error(text, dir / "channel.toml");
    EXPECT_NE(m.find("[release]"), std::string::npos) << m;
    EXPECT_NE(m.find("channel.toml"), std::string::npos) << m;
    fs::remove_all(dir);
}

TEST(Inflow, BadHydrographsAndInletsNameTheFileAndKey) {
    const fs::path dir = fs::temp_directory_path() / ("debrisflow_inflow_errors_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto message = [&](const std::string& hydrograph) -> std::string {
        try {
            load_case(write_channel(dir.string(), hydrograph));
        } catch (const std::exception& e) {
            return e.what();
        }
        return "";
    };
    std::string m = message("hydrograph = [[0.0, 0.0], [2.0, -1.0]]");
    EXPECT_NE(m.find("inflow[0].hydrograph"), std::string::npos) << m;
    EXPECT_NE(m.find("negative discharge"), std::string::npos) << m;
    m = message("hydrograph = [[0.0, 1.0], [2.0, 1.0], [1.0, 0.0]]");
    EXPECT_NE(m.find("increasing order"), std::string::npos) << m;
    m = message("hydrograph = [[0.0, 1.0]]");
    EXPECT_NE(m.find("at least two"), std::string::npos) << m;
    m = message("hydrograph_file = \"missing.csv\"");
    EXPECT_NE(m.find("inflow[0].hydrograph_file"), std::string::npos) << m;
    EXPECT_NE(m.find("missing.csv"), std::string::npos) << m;
    std::ofstream(dir / "q.csv") << "time_s,discharge_m3s\n0,0\n2,2.4\n6,abc\n";
    m = message("hydrograph_file = \"q.csv\"");
    EXPECT_NE(m.find("line 4"), std::string::npos) << m;
    std::ofstream(dir / "q.csv") << "time_s,discharge_m3s\n0,0\n2,2.4 0\n6,2.4\n";  // a row with text after its number
    m = message("hydrograph_file = \"q.csv\"");
    EXPECT_NE(m.find("line 3 is \"2,2.4 0\""), std::string::npos) << m;
    // semicolons with decimal commas: refused (the comma was read as a third column: 45,7 -> 45)
    std::ofstream(dir / "q.csv") << "time_s;discharge_m3s\n0;0\n20;45,7\n60;0\n";
    m = message("hydrograph_file = \"q.csv\"");
    EXPECT_NE(m.find("line 3 is \"20;45,7\" (a decimal comma"), std::string::npos) << m;
    std::ofstream(dir / "q.csv") << "time_s;discharge_m3s\n0;0\n20;45.7\n60;0\n";  // semicolons with points: read
    EXPECT_EQ(message("hydrograph_file = \"q.csv\""), "");
    // a row that is not numbers after the first row: refused, not skipped (a nan row, a text row)
    std::ofstream(dir / "q.csv") << "time_s,discharge_m3s\n0,0\nnan,60\n90,0\n";
    m = message("hydrograph_file = \"q.csv\"");
    EXPECT_NE(m.find("expected finite numbers; point 2 (nan s, 60 m3/s) is not"), std::string::npos) << m;
    std::ofstream(dir / "q.csv") << "time_s,discharge_m3s\n0,0\nmissing,value\n90,0\n";
    m = message("hydrograph_file = \"q.csv\"");
    EXPECT_NE(m.find("line 3 is \"missing,value\""), std::string::npos) << m;
    std::ofstream(dir / "q.csv") << "# comment\ntime_s,discharge_m3s\n0,0\n\n# a pause\n2,2.4\n8,0\n";  // blank and # lines anywhere
    EXPECT_EQ(message("hydrograph_file = \"q.csv\""), "");
    std::ofstream(dir / "q.csv") << "time_min,discharge_m3s\n0,0\n0.1,2.4\n";  // minutes
    m = message("hydrograph_file = \"q.csv\"");
    EXPECT_NE(m.find("inflow[0].hydrograph_file': expected time in s and discharge in m3/s"), std::string::npos) << m;
    EXPECT_NE(m.find("names 'min'"), std::string::npos) << m;
    std::ofstream(dir / "q.csv") << "time [s],discharge [l/s]\n0,0\n2,2400\n";  // litres per second
    EXPECT_NE(message("hydrograph_file = \"q.csv\"").find("names 'l/s'"), std::string::npos);
    // other spellings of other units: each column's unit is read ([..], (..), after '_' or ' ');
    // they were read as s and m3/s (hours as seconds, cubic feet as cubic metres)
    for (const auto& [header, unit] : std::vector<std::pair<std::string, std::string>>{
             {"time_hr,discharge_m3s", "hr"}, {"time_days,discharge_m3s", "days"}, {"time_ms,discharge_m3s", "ms"},
             {"time_s,discharge_cfs", "cfs"}, {"time (s),discharge [ft3/s]", "ft3/s"}, {"time_s,discharge_lps", "lps"}}) {
        std::ofstream(dir / "q.csv") << header << "\n0,0\n2,2.4\n8,0\n";
        EXPECT_NE(message("hydrograph_file = \"q.csv\"").find("names '" + unit + "'"), std::string::npos) << header;
    }
    for (const std::string header : {"time,discharge", "t [s];Q [m3/s]", "time s,discharge m3/s", "time_sec,Q_m3_per_s",
                                     "t,Q_total", "elapsed time,flow rate", "Illgraben event 2005\ntime,total_discharge"}) {
        std::ofstream(dir / "q.csv") << header << "\n0,0\n2,2.4\n8,0\n";
        EXPECT_EQ(message("hydrograph_file = \"q.csv\""), "") << header;
    }
    std::ofstream(dir / "q.csv") << "time_s,discharge_m3s\n0,0\n2,2.4\n6,2.4\n8,0\n";
    EXPECT_EQ(message("hydrograph_file = \"q.csv\""), "");  // the same hydrograph from a file
    m = message("hydrograph = [[0.0, 1.0], [2.0, 1.0]]\nvelocity = 2.0");
    EXPECT_NE(m.find("inflow[0].velocity"), std::string::npos) << m;
    // the inlet outside the area of interest
    std::string text = test::read_file(write_channel(dir.string(), "hydrograph = [[0.0, 1.0], [2.0, 1.0]]"));
    const auto at = text.find("line = [[500003");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, std::string("line = [[500003").size(), "line = [[499990");
    m = parse_error(text, dir / "channel.toml");
    EXPECT_NE(m.find("inflow[0].line"), std::string::npos) << m;
    EXPECT_NE(m.find("outside"), std::string::npos) << m;
    // a section in the DEM but wholly outside the area of interest (the strip the area leaves at
    // the upper end, x < 0.5 m) never sees the flow
    text = test::read_file(write_channel(dir.string(), "hydrograph = [[0.0, 1.0], [2.0, 1.0]]"));
    const auto sec = text.find("line = [[500018");
    ASSERT_NE(sec, std::string::npos);
    text.replace(sec, std::string("line = [[500018, 4000001], [500018").size(), "line = [[500000.2, 4000001], [500000.2");
    m = parse_error(text, dir / "channel.toml");
    EXPECT_NE(m.find("section[0].line': expected a section line that reaches into the area of interest"), std::string::npos) << m;
    // a section's z_range must meet the flow: the ground along section X lies at about 95-98 m
    auto with_band = [&](const std::string& band) {
        std::string t = test::read_file(write_channel(dir.string(), "hydrograph = [[0.0, 1.0], [2.0, 1.0]]"));
        t.replace(t.find("[monitors]\n"), std::string("[monitors]\n").size(), "z_range = " + band + "\n[monitors]\n");
        return parse_error(t, dir / "channel.toml");
    };
    EXPECT_EQ(with_band("[90.0, 120.0]"), "");
    m = with_band("[5000.0, 6000.0]");  // heights given as elevations of another DEM, or in the wrong unit
    EXPECT_NE(m.find("section[0].z_range': expected a band of elevations [m] that meets the flow; [5000, 6000] lies far above"),
              std::string::npos) << m;
    EXPECT_NE(with_band("[0.0, 5.0]").find("lies below the ground along the section"), std::string::npos);  // heights, not elevations
    fs::remove_all(dir);
}

// What cannot enter within the run warns (case_file.hpp, plan_warnings(), unit_warnings()): the
// part of a hydrograph after output.end_time (16 s here; Q = 1 m3/s to 20 s: 4 of its 20 m3,
// 20%), a surge that starts after it, a release deeper than 50 m (cm?). The case still loads.
TEST(Inflow, WhatCannotEnterWithinTheRunWarns) {
    const fs::path dir = fs::temp_directory_path() / ("debrisflow_inflow_late_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto warnings = [&](const std::string& hydrograph, const Channel& ch = kCoarse) {
        const CaseDefinition c = load_case(write_channel(dir.string(), hydrograph, ch));
        std::vector<std::string> w = plan_warnings(c);
        for (std::string& u : unit_warnings(c)) w.push_back(u);
        return w;
    };
    EXPECT_TRUE(warnings("hydrograph = [[0.0, 1.0], [6.0, 1.0]]").empty());
    std::vector<std::string> w = warnings("hydrograph = [[0.0, 1.0], [20.0, 1.0]]");
    ASSERT_EQ(w.size(), 1u);
    for (const char* part : {"channel.toml: key 'inflow (torrent).hydrograph'", "4 of its 20 m3 (20%) comes after output.end_time = 16 s"})
        EXPECT_NE(w[0].find(part), std::string::npos) << part << " in: " << w[0];
    const std::string surge = "[[surge]]\nname = \"late\"\nstart = 20.0\ndepth = 0.5\npolygon = [[500024, 4000003.5], [500025, 4000003.5], "
                              "[500025, 4000004.5], [500024, 4000004.5]]\n";
    w = warnings("hydrograph = [[0.0, 1.0], [6.0, 1.0]]\n" + surge);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("key 'surge (late).start': the surge starts at 20 s, at or after output.end_time = 16 s"), std::string::npos) << w[0];
    // a discharge window longer than the 16 s run (the default, 1 s, is not warned about)
    std::string text = test::read_file(write_channel(dir.string(), "hydrograph = [[0.0, 1.0], [6.0, 1.0]]"));
    const auto mon = text.find("[monitors]\n");
    ASSERT_NE(mon, std::string::npos);
    text.insert(mon + std::string("[monitors]\n").size(), "discharge_window = 30.0\n");
    w = plan_warnings(parse_case(text, (dir / "channel.toml").string()));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("key 'monitors.discharge_window': 30 s is longer than the run (output.end_time = 16 s)"), std::string::npos) << w[0];
    // an inlet drawn down the channel (along the fall line) instead of across it
    {
        std::string along = test::read_file(write_channel(dir.string(), "hydrograph = [[0.0, 1.0], [6.0, 1.0]]"));
        const auto at = along.find("[[inflow]]\nname = \"torrent\"\nline = [[");
        ASSERT_NE(at, std::string::npos);
        const auto from = at + std::string("[[inflow]]\nname = \"torrent\"\nline = ").size(), to = along.find("]]", from) + 2;
        std::ostringstream line;
        line.precision(10);
        line << "[[" << kX0 + 2.0 << ", " << kY0 + 4.0 << "], [" << kX0 + 6.0 << ", " << kY0 + 4.0 << "]]";
        along.replace(from, to - from, line.str());
        w = plan_warnings(parse_case(along, (dir / "channel.toml").string()));
        ASSERT_EQ(w.size(), 1u);
        EXPECT_NE(w[0].find("key 'inflow (torrent)': its line runs 0 deg from the fall line"), std::string::npos) << w[0];
        EXPECT_NE(w[0].find("an inflow's inlet goes across the flow"), std::string::npos) << w[0];
    }
    Channel deep = kCoarse;
    deep.release_depth = 60.0;
    w = warnings("hydrograph = [[0.0, 1.0], [6.0, 1.0]]", deep);
    // the cm warning, and the sound speed's: Cs = 10 u_max = 60 m/s is under 3 sqrt(g 60 m) = 72.78 m/s
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NE(w[0].find("key 'sound': Cs = 60 m/s is under 3 sqrt(g h) = 72.78 m/s for the flow's 60 m depth"), std::string::npos) << w[0];
    EXPECT_NE(w[1].find("key 'release.depth' = 60 m: over 50 m it looks like cm (60 cm = 0.6 m)"), std::string::npos) << w[1];
    fs::remove_all(dir);
}
