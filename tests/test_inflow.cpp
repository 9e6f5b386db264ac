// Inflow hydrographs ([[inflow]], docs/case-file.md "Inflow hydrographs"): a trapezoidal
// hydrograph of water into a uniform channel (a plane at 15 degrees with a trapezoidal channel
// cut in it, written as an ASCII grid here). The volume that enters is the hydrograph's integral
// to within one particle, and the volume through a section downstream is the same (mass is
// conserved and the channel stores little). Not checked, because it does not hold yet: the
// section's peak discharge. At dp = 0.25 m the stream is 1-2 particles deep and runs in pulses
// (docs/verification.md "Inflow hydrographs").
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

// The channel: 32 m along +x falling at 15 degrees, 8 m across; bed 2 m wide at y = 4 m, banks
// rising at 45 degrees. An inlet across it at x = 3 m, a section at x = 18 m.
std::string write_channel(const std::string& dir, const std::string& hydrograph) {
    const double cell = 0.25, L = 32.0, W = 8.0;
    const int nx = static_cast<int>(L / cell) + 1, ny = static_cast<int>(W / cell) + 1;
    {
        std::ofstream o(dir + "/channel.asc");
        o.precision(10);
        o << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << kX0 - 0.5 * cell << "\nyllcorner " << kY0 - 0.5 * cell
          << "\ncellsize " << cell << "\n";
        for (int j = ny - 1; j >= 0; --j) {  // rows from the north
            const double y = j * cell;
            for (int i = 0; i < nx; ++i)
                o << 100.0 - i * cell * std::tan(15.0 * 3.14159265358979323846 / 180.0) + std::max(0.0, std::abs(y - 4.0) - 1.0)
                  << ' ';
            o << '\n';
        }
    }
    std::ostringstream c;
    c.precision(10);
    c << "[case]\nname = \"channel\"\n[terrain]\ndem = \"channel.asc\"\ncrs = \"EPSG:32633\"\naoi = [" << kX0 + 0.5 << ", "
      << kY0 + 0.5 << ", " << kX0 + L - 0.5 << ", " << kY0 + W - 0.5 << "]\nheadroom = 5.0\n"
      << "[release]\npolygon = [[" << kX0 + 28 << ", " << kY0 + 3.5 << "], [" << kX0 + 29 << ", " << kY0 + 3.5 << "], ["
      << kX0 + 29 << ", " << kY0 + 4.5 << "], [" << kX0 + 28 << ", " << kY0 + 4.5 << "]]\ndepth = 0.25\n"
      << "[[inflow]]\nname = \"torrent\"\nline = [[" << kX0 + 3 << ", " << kY0 + 1 << "], [" << kX0 + 3 << ", " << kY0 + 7
      << "]]\ndepth = 0.5\n" << hydrograph << "\n"
      << "[[section]]\nname = \"X\"\nline = [[" << kX0 + 18 << ", " << kY0 + 1 << "], [" << kX0 + 18 << ", " << kY0 + 7 << "]]\n"
      << "[monitors]\ninterval = 0.1\n"
      << "[material]\nrho0 = 1000.0\nrheology = \"newtonian\"\nmu = 0.01\n"
      << "[sound]\nu_max = 6.0\n[numerics]\ndp = 0.25\n"
      << "[output]\nend_time = 16.0\ninterval = 4.0\nsnapshots = false\n";
    std::ofstream(dir + "/channel.toml") << c.str();
    return dir + "/channel.toml";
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
    std::ofstream(dir / "q.csv") << "time_s,discharge_m3s\n0,0\n2,2.4\n6,2.4\n8,0\n";
    EXPECT_EQ(message("hydrograph_file = \"q.csv\""), "");  // the same hydrograph from a file
    m = message("hydrograph = [[0.0, 1.0], [2.0, 1.0]]\nvelocity = 2.0");
    EXPECT_NE(m.find("inflow[0].velocity"), std::string::npos) << m;
    // the inlet outside the area of interest
    std::string text = test::read_file(write_channel(dir.string(), "hydrograph = [[0.0, 1.0], [2.0, 1.0]]"));
    const std::string from = "line = [[" + std::to_string(static_cast<long long>(kX0 + 3));
    const auto at = text.find("line = [[500003");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, std::string("line = [[500003").size(), "line = [[499990");
    try {
        parse_case(text, (dir / "channel.toml").string());
        ADD_FAILURE() << "an inlet outside the area of interest";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("inflow[0].line"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}
