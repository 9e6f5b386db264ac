// Monitors and maps (issue 4): discharge through a section, force and pressure on a wall,
// depth and inundation from particles, hydrograph figures, the GeoTIFFs and run.h5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>

#include "debrisflow/reporting/design_loads.hpp"
#include "debrisflow/reporting/flow_maps.hpp"
#include "debrisflow/reporting/hydrograph.hpp"
#include "debrisflow/reporting/report.hpp"
#include "debrisflow/reporting/results_hdf5.hpp"
#include "debrisflow/reporting/run_files.hpp"
#include "debrisflow/scenarios/run_case.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "debrisflow/terrain/vector_io.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "test_support.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {

std::string temp_dir(const std::string& name) {
    const fs::path p = fs::temp_directory_path() / ("debrisflow_" + name);
    fs::remove_all(p);
    return p.string();
}

// A slab of fluid particles on the lattice (i + 1/2) dp over [x0, x1] x [y0, y1], `layers` thick.
ParticleSet slab(double dp, double x0, double x1, double y0, double y1, int layers, double rho0) {
    ParticleSet ps;
    for (int k = 0; k < layers; ++k)
        for (double y = y0 + 0.5 * dp; y < y1; y += dp)
            for (double x = x0 + 0.5 * dp; x < x1; x += dp)
                ps.add(x, y, (k + 0.5) * dp, rho0 * dp * dp * dp, rho0, Kind::Fluid, 0);
    return ps;
}

Raster grid(double x0, double y0, int nx, int ny, double cell) {
    Raster g;
    g.nx = nx;
    g.ny = ny;
    g.x0 = x0;
    g.y0 = y0;
    g.dx = g.dy = cell;
    g.z.assign(static_cast<std::size_t>(nx) * ny, 0.0);
    g.crs_wkt = crs_wkt_from("EPSG:32632", "test grid");
    return g;
}

// A terrain case over `dem` in a folder of its own: the DEM as dem_file there and the case file
// (whose [terrain] names dem_file); returns the case file's path.
std::string write_terrain_case(const std::string& name, const Raster& dem, const std::string& dem_file, const std::string& toml) {
    const std::string dir = temp_dir(name);
    fs::create_directories(dir);
    write_geotiff(dir + "/" + dem_file, dem, "elevation");
    std::ofstream(dir + "/case.toml") << toml;
    return dir + "/case.toml";
}

}  // namespace

TEST(Hydrograph, PeakArrivalAndVolumeOfASyntheticSeriesAreExact) {
    // Q rises linearly to 12 m3/s at t = 6 s and falls back to 0 at t = 12 s, sampled every 0.5 s
    std::vector<double> t, q;
    for (int k = 1; k <= 30; ++k) {
        t.push_back(0.5 * k);
        q.push_back(std::max(0.0, 12.0 - 2.0 * std::abs(0.5 * k - 6.0)));
    }
    const HydrographStats s = hydrograph_stats(t, q, 0.0, 3.0);
    EXPECT_NEAR(s.peak_m3s, 12.0, 1e-12);
    EXPECT_NEAR(s.time_of_peak_s, 6.0, 1e-12);
    EXPECT_NEAR(s.arrival_s, 1.5, 1e-12);  // first sample with Q >= 3: Q(1.5) = 3
    // piecewise-constant intervals of 0.5 s: 0.5 * sum(Q) = 0.5 * 144 = 72 m3 (the triangle's area)
    EXPECT_NEAR(s.volume_m3, 72.0, 1e-9);
    const HydrographStats d = hydrograph_stats(t, q, 0.0);  // default threshold: 5% of the peak
    EXPECT_NEAR(d.threshold_m3s, 0.6, 1e-12);
    EXPECT_NEAR(d.arrival_s, 0.5, 1e-12);  // Q(0.5) = 1 >= 0.6
    const HydrographStats none = hydrograph_stats(t, std::vector<double>(30, 0.0), 0.0);
    EXPECT_LT(none.arrival_s, 0.0);
}

TEST(FlowMaps, DepthOfAUniformSlabIsItsThickness) {
    // 5 layers of dp = 0.4 m: a 2.0 m slab over [3.0, 17.4] x [2.2, 10.2]; cells of 1.3 m that
    // do not line up with the lattice
    const double dp = 0.4, rho0 = 2000.0;
    const ParticleSet ps = slab(dp, 3.0, 17.4, 2.2, 10.2, 5, rho0);
    const Raster g = grid(0.0, 14.0, 16, 11, 1.3);
    MapSpec footprint;
    footprint.smoothing_radius_m = 0.0;  // each particle on its dp x dp square
    FlowMaps maps(g, dp, rho0, footprint, 2 * 1.73 * dp);
    maps.sample(0.0, ps, LocalFrame{});
    const Raster& h = maps.depth();
    int inside = 0;
    double worst = 0.0, volume = 0.0;
    for (int r = 0; r < h.ny; ++r)
        for (int c = 0; c < h.nx; ++c) {
            volume += h.at(c, r) * 1.3 * 1.3;
            const bool full = h.x0 + c * 1.3 >= 3.0 && h.x0 + (c + 1) * 1.3 <= 17.4 && h.y0 - (r + 1) * 1.3 >= 2.2 &&
                              h.y0 - r * 1.3 <= 10.2;
            if (!full) continue;
            ++inside;
            worst = std::max(worst, std::abs(h.at(c, r) - 2.0));
        }
    std::printf("slab: %d interior cells, worst depth error %.2e m (dp/2 = %.2f m)\n", inside, worst, dp / 2);
    ASSERT_GT(inside, 40);
    EXPECT_LT(worst, 0.5 * dp);
    EXPECT_LT(worst, 1e-5);  // the footprints tile the plane: exact up to the float positions (7 digits)
    EXPECT_NEAR(volume, 14.4 * 8.0 * 2.0, 1e-6);  // no volume is lost or made
    // the default kernel (R = 2h = 1.38 m): the thickness where the cell lies a radius inside the
    // slab, the same volume
    FlowMaps smooth(g, dp, rho0, MapSpec{}, 2 * 1.73 * dp);
    smooth.sample(0.0, ps, LocalFrame{});
    const double R = smooth.smoothing_radius_m();
    double worst_k = 0, volume_k = 0;
    int deep = 0;
    for (int r = 0; r < h.ny; ++r)
        for (int c = 0; c < h.nx; ++c) {
            const double d = smooth.depth().at(c, r);
            volume_k += d * 1.3 * 1.3;
            const double x = h.centre_x(c), y = h.centre_y(r);
            if (x - R < 3.0 || x + R > 17.4 || y - R < 2.2 || y + R > 10.2) continue;
            ++deep;
            worst_k = std::max(worst_k, std::abs(d - 2.0));
        }
    std::printf("slab, kernel R = %.2f m: %d cells a radius inside, worst depth error %.2e m\n", R, deep, worst_k);
    ASSERT_GT(deep, 20);
    EXPECT_LT(worst_k, 0.01 * 2.0);
    EXPECT_NEAR(volume_k, 14.4 * 8.0 * 2.0, 1e-6);
}

TEST(FlowMaps, InundatedAreaOfAKnownFootprintWithinOneCellRowAndTheKernel) {
    // a disc of radius 12 m, 3 layers of 0.25 m (0.75 m > the 0.1 m threshold), cells of 1 m
    const double dp = 0.25, R = 12.0, cx = 20.3, cy = 19.6, support = 2 * 1.73 * dp;
    ParticleSet ps;
    for (int k = 0; k < 3; ++k)
        for (double y = 0.5 * dp; y < 40; y += dp)
            for (double x = 0.5 * dp; x < 40; x += dp)
                if (std::hypot(x - cx, y - cy) < R) ps.add(x, y, (k + 0.5) * dp, 1000 * dp * dp * dp, 1000, Kind::Fluid, 0);
    const Raster g = grid(0.0, 40.0, 40, 40, 1.0);
    const double exact = M_PI * R * R, row = 2 * M_PI * R * 1.0;  // one cell row along the perimeter
    // the default maps: the volume spread over the kernel's support (0.865 m); the edge, where
    // the depth falls through 0.1 m, moves out by less than that radius
    FlowMaps maps(g, dp, 1000.0, MapSpec{}, support);
    maps.sample(0.0, ps, LocalFrame{});
    EXPECT_NEAR(maps.smoothing_radius_m(), support, 1e-12);
    const double a = maps.inundated_area_m2();
    const std::string path = temp_dir("inundation.geojson");
    write_region_polygons(path, maps.inundation(), maps.max_depth(), 0.0, "inundation");
    double poly_area = 0.0;
    for (const auto& f : read_features(path, g.crs_wkt))
        for (const auto& p : f.polygons) poly_area += p.area();
    std::printf("inundated area %.1f m2 (raster), %.1f m2 (polygons) vs pi R^2 = %.1f m2 (one cell row: %.1f m2, the kernel: %.1f m2)\n", a,
                poly_area, exact, row, 2 * M_PI * R * support);
    EXPECT_NEAR(a, exact, row + 2 * M_PI * R * support);
    EXPECT_NEAR(poly_area, a, 1e-6);  // the polygons are the raster's cells
    // as regions: one polygon carrying its area and largest depth; a minimum area above the
    // disc's leaves nothing
    const std::string regions = temp_dir("regions.geojson");
    EXPECT_EQ(write_region_polygons(regions, maps.inundation(), maps.max_depth(), maps.min_polygon_area_m2(), "inundation"), 1u);
    const auto feats = read_features(regions, g.crs_wkt);
    ASSERT_EQ(feats.size(), 1u);
    EXPECT_NEAR(std::stod(feats[0].attribute("area_m2")), a, 1e-6);
    EXPECT_NEAR(std::stod(feats[0].attribute("max_depth_m")), 0.75, 0.02 * 0.75);
    EXPECT_EQ(write_region_polygons(regions, maps.inundation(), maps.max_depth(), 2 * a, "inundation"), 0u);
    EXPECT_TRUE(read_features(regions, g.crs_wkt).empty());
    // the disc's volume is kept and its interior keeps its depth
    double volume = 0;
    for (double h : maps.depth().z) volume += h;
    EXPECT_NEAR(volume, static_cast<double>(ps.size()) * dp * dp * dp, 1e-6 * volume);
    EXPECT_NEAR(maps.depth().at(20, 20), 0.75, 0.02 * 0.75);
    // inside a zone covering the left half of the disc
    const Polygon left = rectangle(0.0, 0.0, 20.0, 40.0);
    EXPECT_NEAR(maps.inundated_area_m2(&left), 0.5 * a, 0.5 * row + 2 * R);
    // the footprint method: within one cell row of the disc
    MapSpec footprint;
    footprint.smoothing_radius_m = 0.0;
    FlowMaps squares(g, dp, 1000.0, footprint, support);
    squares.sample(0.0, ps, LocalFrame{});
    EXPECT_NEAR(squares.inundated_area_m2(), exact, row);
}

TEST(FlowMaps, ALoneParticleIsNoInundationWhenTheKernelSpreadsIt) {
    // one particle of dp = 1 m on 1 m cells: the footprint method makes it 1 m deep; the kernel
    // (R = 2h = 3.46 m) spreads its 1 m3 to about 7 / (pi R^2) = 0.19 m, still above 0.1 m, and
    // the maps say so; at dp = 0.25 m (R = 0.865 m) it stays below 0.1 m and inundates nothing
    const Raster g = grid(0.0, 20.0, 20, 20, 1.0);
    for (double dp : {1.0, 0.25}) {
        ParticleSet ps;
        ps.add(10.5, 9.5, 0.5 * dp, 1000 * dp * dp * dp, 1000, Kind::Fluid, 0);  // a cell centre
        ps.add(4.3, 4.6, 0.5 * dp, 1000 * dp * dp * dp, 1000, Kind::Fluid, 0);   // its square on 4 cells, 6 m away
        const double support = 2 * 1.73 * dp;
        FlowMaps maps(g, dp, 1000.0, MapSpec{}, support);
        maps.sample(0.0, ps, LocalFrame{});
        double top = 0, volume = 0;
        for (double h : maps.depth().z) {
            top = std::max(top, h);
            volume += h;
        }
        std::printf("dp %.2f m: a lone particle's largest depth %.4f m (bound %.4f m, 7 V / (pi R^2) = %.4f m)\n", dp, top,
                    maps.lone_particle_depth_m(), 7 * dp * dp * dp / (M_PI * support * support));
        EXPECT_NEAR(volume, 2 * dp * dp * dp, 1e-9);
        EXPECT_LE(top, maps.lone_particle_depth_m() + 1e-12);
        if (dp == 1.0) {
            EXPECT_NEAR(top, 7 / (M_PI * support * support), 0.05 * top);  // the kernel's discrete sum
            EXPECT_GT(maps.lone_particle_depth_m(), 0.1);
        } else {
            EXPECT_LT(maps.lone_particle_depth_m(), 0.1);
            EXPECT_NEAR(maps.inundated_area_m2(), 0.0, 1e-12);
        }
    }
}

TEST(DesignLoads, TheFormulasForAKnownFlow) {
    // rho 2000 kg/m3, v 10 m/s, h 2 m, w 5 m (the loaded face 10 m2), the default coefficients;
    // the values evaluated by hand from the formulas as published (design_loads.hpp)
    const auto f = design_formulas({2.0, 10.0, 5.0}, 2000.0, LoadSpec{});
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[0].name, "hydrodynamic");  // 1.5 rho v^2
    EXPECT_NEAR(f[0].pressure_Pa, 300000.0, 1.0);
    EXPECT_NEAR(f[0].force_N, 3.0e6, 10.0);
    EXPECT_EQ(f[1].name, "hydrostatic");  // 7 rho g h at the base, triangular
    EXPECT_NEAR(f[1].pressure_Pa, 274680.0, 1.0);
    EXPECT_NEAR(f[1].force_N, 1373400.0, 10.0);
    EXPECT_EQ(f[2].name, "hubl_holzinger_2003");  // 5 rho v^0.8 (g h)^0.6
    EXPECT_NEAR(f[2].pressure_Pa, 376373.8, 1.0);
    EXPECT_NEAR(f[2].force_N, 3763738.2, 10.0);
    EXPECT_EQ(f[3].name, "kwan_2012");  // 2.5 rho v^2 h w + 1/2 rho g h^2 w
    EXPECT_NEAR(f[3].force_N, 5196200.0, 10.0);
    EXPECT_NEAR(f[3].pressure_Pa, 519620.0, 1.0);
    // a flow at rest loads only hydrostatically
    const auto still = design_formulas({2.0, 0.0, 5.0}, 2000.0, LoadSpec{});
    EXPECT_NEAR(still[0].force_N, 0.0, 1e-9);
    EXPECT_NEAR(still[3].force_N, 0.5 * 2000.0 * 9.81 * 4.0 * 5.0, 1e-6);
}

TEST(DesignLoads, TheLoadCellFilterAveragesOverItsWindow) {
    std::vector<double> t, spike, step;
    for (int k = 0; k <= 40; ++k) {
        t.push_back(0.1 * k);
        spike.push_back(k == 20 ? 10.0 : 0.0);
        step.push_back(k >= 10 && k < 30 ? 1.0 : 0.0);
    }
    // the series is the straight lines between its samples, averaged over the window: a
    // one-sample spike of 10 is a triangle of area 1 (0.2 s wide), and 0.5 s windows that hold it
    // read 2; the impulse is kept where whole windows hold the spike (the trapezoid of the
    // averaged series: 1, as the spike's own)
    const auto a = moving_average(t, spike, 0.5);
    EXPECT_NEAR(*std::max_element(a.begin(), a.end()), 2.0, 1e-12);
    double impulse = 0;
    for (std::size_t k = 1; k < t.size(); ++k) impulse += 0.5 * (a[k] + a[k - 1]) * (t[k] - t[k - 1]);
    EXPECT_NEAR(impulse, 1.0, 0.05);
    // a plateau longer than the window keeps its level
    const auto b = moving_average(t, step, 0.5);
    EXPECT_NEAR(*std::max_element(b.begin(), b.end()), 1.0, 1e-12);
    EXPECT_NEAR(b[20], 1.0, 1e-12);
    // no window: unchanged
    EXPECT_EQ(moving_average(t, spike, 0.0), spike);
    // the sample times do not move it: a ramp sampled every 0.5 s with a step's jitter of
    // +-3 ms, averaged over 1 s, reads the ramp itself (a count of the samples in the window took
    // 2 of them on one side, 0.25 below, or 3, by the jitter)
    std::vector<double> tj, ramp;
    for (int k = 0; k <= 20; ++k) {
        tj.push_back(0.5 * k + (k % 2 ? 0.003 : -0.003));
        ramp.push_back(2.0 * tj.back());
    }
    const auto r = moving_average(tj, ramp, 1.0);
    for (int k = 1; k < 19; ++k)  // (the samples whose window lies within the series: 0.503-9.003 s)
        EXPECT_NEAR(r[static_cast<std::size_t>(k)], ramp[static_cast<std::size_t>(k)], 1e-9) << k;
    // the peak is taken where the whole window fits (within half a sample spacing): a spike at
    // the first sample (the half triangle of area 0.5) read over the 0.45 s of the first window
    // that fits, at 0.2 s, not over the 0.25 s at the first sample, where it would weigh double
    std::vector<double> first(t.size(), 0.0);
    first[0] = 10.0;
    const SeriesPeak p = filtered_peak(t, first, 0.5);
    EXPECT_NEAR(p.value, 0.5 / 0.45, 1e-12);
    EXPECT_NEAR(p.time_s, 0.2, 1e-12);
    const SeriesPeak sp = filtered_peak(t, spike, 0.5);  // the windows that hold the whole spike: 1.9-2.1 s
    EXPECT_NEAR(sp.value, 2.0, 1e-12);
    EXPECT_GE(sp.time_s, 1.9 - 1e-12);
    EXPECT_LE(sp.time_s, 2.1 + 1e-12);
    EXPECT_NEAR(filtered_peak(t, step, 0.5).value, 1.0, 1e-12);
    EXPECT_FALSE(p.cut_by_end);
    EXPECT_FALSE(filtered_peak(t, step, 0.5).cut_by_end);
    // a run that ends during the impact: the spike in the last sample is within half a window of
    // the end, so the last samples count over what of their window fits (the last: 0.25 s, the
    // half triangle of area 0.5: 2) and the peak says it was cut; it read 0 at t = 0.2 s, a load
    // no one would design for
    std::vector<double> last(t.size(), 0.0);
    last.back() = 10.0;
    const SeriesPeak cut = filtered_peak(t, last, 0.5);
    EXPECT_TRUE(cut.cut_by_end);
    EXPECT_NEAR(cut.value, 2.0, 1e-12);
    EXPECT_NEAR(cut.time_s, 4.0, 1e-12);
}

TEST(FlowMaps, IntensityClassesFollowTheRule) {
    const IntensityRule either{};  // high: h > 1 or v h > 1; medium: h > 0.5 or v h > 0.5
    EXPECT_EQ(intensity_class(0.05, 5.0, 0.1, either), 0);  // not inundated
    EXPECT_EQ(intensity_class(1.2, 0.0, 0.1, either), 3);
    EXPECT_EQ(intensity_class(0.3, 1.2, 0.1, either), 3);
    EXPECT_EQ(intensity_class(0.6, 0.1, 0.1, either), 2);
    EXPECT_EQ(intensity_class(0.2, 0.1, 0.1, either), 1);
    IntensityRule both = either;
    both.use_and = true;
    EXPECT_EQ(intensity_class(1.2, 0.4, 0.1, both), 1);
    EXPECT_EQ(intensity_class(1.2, 1.2, 0.1, both), 3);
    EXPECT_EQ(intensity_class(0.7, 0.7, 0.1, both), 2);
}

TEST(Monitors, DischargeOfAUniformPeriodicFlowIsUA) {
    const double u = 1.0, area = 0.2 * 0.6;  // 4 layers of 0.05 m across the 0.6 m wide box
    const CaseDefinition c = parse_case(test::uniform_flow_case(u, 2.0), "uniform_flow.toml");
    const std::string out = temp_dir("uniform_flow");
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const RunSummary j = read_run_summary(out + "/summary.json");
    const SectionSummary& sec = j.sections.at(0);
    const double T = j.simulated_time_s;
    const Series q = read_series_csv(out + "/sections.csv");
    const auto qs = q.column("X_Q_m3s");
    const double mean_q = std::accumulate(qs.begin() + 1, qs.end(), 0.0) / static_cast<double>(qs.size() - 1);
    std::printf("uniform flow: volume %.4f m3 in %.3f s (u A T = %.4f m3), mean Q %.4f m3/s vs u A = %.4f m3/s\n",
                sec.volume_m3, T, u * area * T, mean_q, u * area);
    EXPECT_NEAR(sec.volume_m3, u * area * T, 0.05 * u * area * T);
    EXPECT_NEAR(mean_q, u * area, 0.05 * u * area);
    EXPECT_NEAR(sec.peak_discharge_m3s, u * area, 0.5 * u * area);  // one interval's count
    // the flow depth (0.2 m) and the velocity across the section, from the band along its line
    const auto h = q.column("X_flow_depth_m"), v = q.column("X_velocity_ms");
    std::printf("flow depth %.4f m (largest %.4f m) vs 0.2 m, velocity %.4f m/s vs %.1f m/s\n", h.back(),
                sec.max_flow_depth_m, v.back(), u);
    EXPECT_NEAR(h.back(), 0.2, 0.05 * 0.2);
    EXPECT_NEAR(sec.max_flow_depth_m, 0.2, 0.05 * 0.2);
    EXPECT_NEAR(v.back(), u, 0.05 * u);
    EXPECT_NEAR(sec.max_velocity_ms, u, 0.05 * u);
    // 4 particles through the depth: no resolution warning
    for (const auto& w : j.warnings) EXPECT_EQ(w.find("particles deep"), std::string::npos) << w;
    // the reverse flow gives the negative discharge
    const std::string back = temp_dir("uniform_flow_back");
    ASSERT_TRUE(run_case(parse_case(test::uniform_flow_case(-u, 2.0), "uniform_flow.toml"), test::quiet(back)).ok);
    const RunSummary jb = read_run_summary(back + "/summary.json");
    EXPECT_NEAR(jb.sections.at(0).volume_m3, -u * area * T, 0.05 * u * area * T);
    EXPECT_NEAR(read_series_csv(back + "/sections.csv").column("X_velocity_ms").back(), -u, 0.05 * u);
}

TEST(Monitors, AFlowTwoParticlesDeepWarnsThatItsSectionIsNotResolved) {
    std::string text = test::uniform_flow_case(1.0, 0.3);
    const std::string top = "max = [1.0, 0.6, 0.5]";
    text.replace(text.find(top), top.size(), "max = [1.0, 0.6, 0.4]");  // 2 layers of 0.05 m
    const std::string out = temp_dir("uniform_flow_thin");
    ASSERT_TRUE(run_case(parse_case(text, "uniform_flow.toml"), test::quiet(out)).ok);
    const RunSummary j = read_run_summary(out + "/summary.json");
    EXPECT_NEAR(j.sections.at(0).max_flow_depth_m, 0.1, 0.05 * 0.1);
    int warned = 0;
    for (const auto& w : j.warnings)
        if (w.find("section 'X'") != std::string::npos && w.find("2 particles deep") != std::string::npos) ++warned;
    EXPECT_EQ(warned, 1);
}

// The largest flow depth at a section is of every step, not of the samples: a slug 4 layers deep
// (0.2 m) and 0.3 m long crosses the section at 1 m/s between two samples 1 s apart (a periodic
// box 1 m long: at both samples it sits at x = 0-0.3, away from the section at x = 0.5).
TEST(Monitors, AFrontPassingBetweenTwoSamplesSetsTheLargestFlowDepth) {
    std::string text = test::uniform_flow_case(1.0, 1.0);
    const auto set = [&](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
    set("min = [0.0, 0.0, 0.3]\nmax = [1.0, 0.6, 0.5]", "min = [0.0, 0.0, 0.3]\nmax = [0.3, 0.6, 0.5]");
    set("[monitors]\ninterval = 0.1", "[monitors]\ninterval = 1.0");
    const std::string out = temp_dir("slug_between_samples");
    ASSERT_TRUE(run_case(parse_case(text, "slug.toml"), test::quiet(out)).ok);
    const RunSummary j = read_run_summary(out + "/summary.json");
    const SectionSummary& sec = j.sections.at(0);
    const auto h = read_series_csv(out + "/sections.csv").column("X_flow_depth_m");
    const double sampled = *std::max_element(h.begin(), h.end());
    std::printf("slug: largest flow depth %.4f m (samples: %zu, their largest %.4f m) vs 0.2 m; volume %.4f vs %.4f m3\n",
                sec.max_flow_depth_m, h.size(), sampled, sec.volume_m3, 0.3 * 0.6 * 0.2);
    EXPECT_LT(sampled, 0.05);  // the samples miss the slug
    EXPECT_NEAR(sec.max_flow_depth_m, 0.2, 0.05 * 0.2);
    EXPECT_NEAR(sec.volume_m3, 0.3 * 0.6 * 0.2, 0.05 * 0.3 * 0.6 * 0.2);  // it crossed once
}

TEST(Monitors, InterruptedRunResumesToTheSameSeries) {
    CaseDefinition c = parse_case(test::uniform_flow_case(1.0, 0.6), "uniform_flow.toml");
    c.output.end_time = 0.6;
    c.output.interval = 0.2;
    const std::string whole = temp_dir("mon_whole"), parts = temp_dir("mon_parts");
    ASSERT_TRUE(run_case(c, test::quiet(whole)).ok);
    // a stop request: the run ends after its first step with a checkpoint and the monitor state
    std::atomic<bool> stop{true};
    ASSERT_TRUE(run_case(c, test::quiet(parts, false, &stop)).interrupted);
    const RunResult second = run_case(c, test::quiet(parts, true));
    ASSERT_TRUE(second.ok) << second.error;
    const Series a = read_series_csv(whole + "/sections.csv"), b = read_series_csv(parts + "/sections.csv");
    ASSERT_EQ(a.rows.size(), b.rows.size());
    for (std::size_t k = 0; k < a.rows.size(); ++k)
        for (std::size_t m = 0; m < a.rows[k].size(); ++m) EXPECT_NEAR(a.rows[k][m], b.rows[k][m], 1e-9) << k << "," << m;
}

// A run that reached its end_time is extended by --resume with a later one, to the series of
// the longer run (the output interval, 0.5 s, is longer than the first end, 0.3 s: the only
// checkpoint is the end's own; without it the resume started again at t = 0).
TEST(Monitors, ACompletedRunIsExtendedByResumingWithALaterEnd) {
    CaseDefinition c = parse_case(test::uniform_flow_case(1.0, 0.6), "uniform_flow.toml");
    c.output.interval = 0.5;
    const std::string whole = temp_dir("mon_long"), parts = temp_dir("mon_extended");
    const RunResult full = run_case(c, test::quiet(whole));
    ASSERT_TRUE(full.ok);
    CaseDefinition shorter = c;
    shorter.output.end_time = 0.3;
    ASSERT_TRUE(run_case(shorter, test::quiet(parts)).ok);
    ASSERT_TRUE(fs::exists(parts + "/checkpoint.bin"));
    const RunResult rest = run_case(c, test::quiet(parts, true));
    ASSERT_TRUE(rest.ok) << rest.error;
    EXPECT_EQ(rest.steps, full.steps);
    const Series a = read_series_csv(whole + "/sections.csv"), b = read_series_csv(parts + "/sections.csv");
    ASSERT_EQ(a.rows.size(), b.rows.size());
    for (std::size_t k = 0; k < a.rows.size(); ++k)
        for (std::size_t m = 0; m < a.rows[k].size(); ++m) EXPECT_NEAR(a.rows[k][m], b.rows[k][m], 1e-9) << k << "," << m;
    const RunSummary ja = read_run_summary(whole + "/summary.json"), jb = read_run_summary(parts + "/summary.json");
    EXPECT_NEAR(jb.simulated_time_s, ja.simulated_time_s, 1e-12);
    EXPECT_NEAR(jb.sections.at(0).volume_m3, ja.sections.at(0).volume_m3, 1e-9);
}

TEST(Monitors, ForceAndPressureOnAWallFromAFluidColumnAtRest) {
    // the hydrostatic tank of data-samples/verification with the right wall monitored
    std::ifstream in(test::sample("verification/hydrostatic_tank.toml"));
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const std::string key = "name = \"right_wall\"";
    text.replace(text.find(key), key.size(), key + "\nface_normal = [1.0, 0.0, 0.0]");
    // a sensor of 0.01 m2 centred at mid-depth (the face particle at z = 0.15 m)
    text += "\n[monitors]\ninterval = 0.1\n[loads]\nfilter_window = 0.2\n"
            "[[pressure_point]]\nstructure = \"right_wall\"\nname = \"S\"\npoint = [0.29, 0.1, 0.15]\narea = 0.01\n";
    CaseDefinition c = parse_case(text, test::sample("verification/hydrostatic_tank.toml"),
                                  {"numerics.dp=0.02", "output.end_time=0.8", "output.snapshots=false"});
    const std::string out = temp_dir("wall_at_rest");
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const Series s = read_series_csv(out + "/structures.csv");
    const double fn = s.column("right_wall_Fn_N").back();  // mean over (0.7, 0.8] s
    const double area = s.column("right_wall_wetted_area_m2").back();
    const double p = s.column("right_wall_mean_pressure_Pa").back();
    const double rho = 1000, g = 9.81, h = 0.3, w = 0.2;
    const double f_exact = 0.5 * rho * g * h * h * w;
    std::printf("wall at rest: F_n %.2f N vs 1/2 rho g h^2 w = %.2f N (%+.2f%%); wetted %.4f m2 vs h w = %.4f m2; "
                "mean pressure %.0f Pa vs rho g h / 2 = %.0f Pa\n",
                fn, f_exact, 100 * (fn / f_exact - 1), area, h * w, p, 0.5 * rho * g * h);
    EXPECT_NEAR(fn, f_exact, 0.05 * f_exact);
    EXPECT_NEAR(area, h * w, 0.02 * w + 1e-9);  // within one particle row
    EXPECT_NEAR(p, 0.5 * rho * g * h, 0.10 * 0.5 * rho * g * h);
    // filtered like a load cell (0.2 s), the force peaks at the static thrust: the column starts
    // hydrostatic, so settling adds no surge
    const SeriesPeak fp = filtered_peak(s.column(0), s.column("right_wall_Fn_N"), 0.2);
    std::printf("wall at rest: filtered peak F_n %.2f N at %.2f s (%+.2f%%)\n", fp.value, fp.time_s,
                100 * (fp.value / f_exact - 1));
    EXPECT_NEAR(fp.value, f_exact, 0.05 * f_exact);
    // the sensor: the mean over a disc around z = 0.15 m of a linear profile is its centre's
    // rho g (h - 0.15 m); the disc's particles cover its area within a particle's share
    const double ps = s.column("right_wall_S_pressure_Pa").back(), p_exact = rho * g * (h - 0.15);
    const RunSummary j = read_run_summary(out + "/summary.json");
    ASSERT_EQ(j.structures.at(0).pressure_points.size(), 1u);
    const PressurePointSummary& sensor = j.structures[0].pressure_points[0];
    ASSERT_TRUE(sensor.covered_area_m2 && sensor.filtered_peak_pressure_Pa);
    std::printf("wall at rest: sensor of 0.01 m2 (covers %.4f m2) reads %.0f Pa vs rho g (h - 0.15) = %.0f Pa (%+.1f%%); "
                "filtered peak %.0f Pa\n",
                *sensor.covered_area_m2, ps, p_exact, 100 * (ps / p_exact - 1), *sensor.filtered_peak_pressure_Pa);
    EXPECT_NEAR(ps, p_exact, 0.05 * p_exact);
    EXPECT_NEAR(*sensor.filtered_peak_pressure_Pa, p_exact, 0.10 * p_exact);
    EXPECT_NEAR(*sensor.covered_area_m2, 0.01, 0.02 * 0.02 * 4);  // within 4 particles' faces
}

// A retention basin's wall carries the thrust of the fluid at rest in its pit, as a box wall
// does: a flat DEM, a pit 2 m deep, the basin's east edge closed (its other edges open: the pit's
// terrain holds the fluid there), water released 1 m deep over the pit. The wall has no single
// normal, so its face particles take their own (those facing the inside only) and the mean
// pressure is the horizontal resultant over the wetted faces it presses on: rho g H / 2, the
// wetted face H L, the face the pit's depth plus the wall's height along the edge. The pit is
// deeper than the terrain's stack under its rim (12 layers at the cliff's slope cap): the rim's
// columns reach down to the floor (cliff_layers()), or the water would run out under them.
TEST(Monitors, ABasinWallCarriesTheHydrostaticThrustOfItsPit) {
    Raster dem = grid(500000.0, 5000008.0, 100, 80, 0.1);  // cells of dp: the pit's rim a step, not a ramp
    for (double& z : dem.z) z = 100.0;
    const std::string case_file = write_terrain_case("basin_at_rest_case", dem, "flat.tif", R"([case]
name = "basin_at_rest"
[terrain]
dem = "flat.tif"
aoi = [500000.5, 5000000.5, 500004.5, 5000007.5]
headroom = 2.0
[release]
polygon = [[500001.0, 5000002.0], [500003.8, 5000002.0], [500003.8, 5000006.0], [500001.0, 5000006.0]]
depth = 1.0
[[basin]]
name = "B"
polygon = [[500001.0, 5000002.0], [500004.0, 5000002.0], [500004.0, 5000006.0], [500001.0, 5000006.0]]
depth = 2.0
wall_height = 0.5
wall_thickness = 0.4
open_edges = [0, 2, 3]
[material]
rho0 = 1000.0
rheology = "newtonian"
mu = 1.0e-3
[numerics]
dp = 0.1
coef_h = 1.5
density_diffusion = "fourtakas"
artificial_viscosity = 0.05
[monitors]
interval = 0.1
[output]
end_time = 1.0
interval = 1.0
snapshots = false
)");
    const CaseDefinition c = load_case(case_file);
    const std::string out = temp_dir("basin_at_rest_run");
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_TRUE(r.ok) << r.error;
    // the means over the last half second (the column's acoustic settling rings about them by 5%)
    const Series s = read_series_csv(out + "/structures.csv");
    auto late_mean = [&](const char* col) {
        const auto t = s.column(0), v = s.column(col);
        double sum = 0;
        int n = 0;
        for (std::size_t k = 0; k < t.size(); ++k)
            if (t[k] > 0.5) sum += v[k], ++n;
        return n ? sum / n : 0.0;
    };
    const double fn = late_mean("B_Fn_N"), area = late_mean("B_wetted_area_m2"), p = late_mean("B_mean_pressure_Pa");
    const RunSummary j = read_run_summary(out + "/summary.json");
    const auto b = std::find_if(j.structures.begin(), j.structures.end(), [](const auto& x) { return x.name == "B"; });
    ASSERT_NE(b, j.structures.end());
    // the fluid's depth in the pit: its volume over the pit's floor inside the wall (3 m x 4 m
    // less the wall's inner half, 0.2 m of the support-thick wall)
    const double rho = 1000, g = 9.81, H = *j.deposit_volume_m3 / (3.0 * 4.0 - 0.2 * 4.0);
    const double L = 4.0;  // the east wall's inner face along y
    std::printf("basin at rest: H %.3f m; F_h %.0f N vs rho g H^2 L / 2 = %.0f N; wetted %.2f m2 vs H L = %.2f m2; mean "
                "pressure %.0f Pa vs rho g H / 2 = %.0f Pa; face %.2f m2 vs (2 + 0.5) L = %.2f m2\n",
                H, fn, 0.5 * rho * g * H * H * L, area, H * L, p, 0.5 * rho * g * H, *b->face_area_m2, 2.5 * L);
    // 10 particles deep: 10% (the box wall of ForceAndPressureOnAWallFromAFluidColumnAtRest, 15
    // deep, holds 5%)
    EXPECT_NEAR(fn, 0.5 * rho * g * H * H * L, 0.10 * 0.5 * rho * g * H * H * L);
    EXPECT_NEAR(p, 0.5 * rho * g * H, 0.10 * 0.5 * rho * g * H);
    EXPECT_NEAR(area, H * L, 0.1 * L + 0.1 * H);  // within a particle row and column
    // the face is the inner one only (both sides would be twice), up to the wall's ends
    EXPECT_NEAR(*b->face_area_m2, 2.5 * L, 0.2 * 2.5 * L);
    EXPECT_NEAR(*b->peak_pressure_Pa, 0.5 * rho * g * H, 0.5 * 0.5 * rho * g * H);  // the settling's surge on top
}

TEST(Monitors, SurgeAgainstAWallCarriesTheReflectedBoresThrust) {
    // data-samples/verification/surge_on_wall.toml at dp = h1 / 6: a stream 0.1 m deep at 1 m/s
    // runs into a wall; shallow-water theory: a bore reflects, the water behind it stands at h2
    // from u1 = (h2 - h1) sqrt(g (h1 + h2) / (2 h1 h2)), and the wall carries 1/2 rho g h2^2 w
    const double rho = 1000, g = 9.81, h1 = 0.1, u1 = 1.0, w = 0.2;
    double lo = h1, hi = 1.0;  // bisection for h2
    for (int k = 0; k < 100; ++k) {
        const double m = 0.5 * (lo + hi);
        ((m - h1) * std::sqrt(g * (h1 + m) / (2 * h1 * m)) < u1 ? lo : hi) = m;
    }
    const double h2 = 0.5 * (lo + hi), thrust = 0.5 * rho * g * h2 * h2 * w;
    CaseDefinition c = load_case(test::sample("verification/surge_on_wall.toml"), {"numerics.dp=0.016667"});
    const std::string out = temp_dir("surge_on_wall");
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const Series s = read_series_csv(out + "/structures.csv");
    // the plateau: after the run-up's first fall-backs (0.25 s), before the rarefaction from the
    // stream's tail reaches the wall (theory: about 0.55 s); the force filtered over 0.2 s
    const auto t = s.column(0);
    const auto f = moving_average(t, s.column("wall_Fn_N"), 0.2), ps = moving_average(t, s.column("wall_S_pressure_Pa"), 0.2);
    double fm = 0, pm = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= 0.25 && t[k] <= 0.5) {
            fm += f[k];
            pm += ps[k];
            ++n;
        }
    ASSERT_GE(n, 20);
    fm /= n;
    pm /= n;
    const RunSummary j = read_run_summary(out + "/summary.json");
    // the surge reaches the wall far below Mach 0.1: no warning on its loads
    EXPECT_LT(j.max_mach, kLoadMachWarning);
    EXPECT_FALSE(test::warned_of_loads(j)) << j.max_mach;
    ASSERT_TRUE(j.structures.at(0).design.has_value());
    const DesignLoadSummary& d = *j.structures[0].design;
    std::printf("surge: h2 %.4f m; plateau force %.1f N vs 1/2 rho g h2^2 w = %.1f N (%+.1f%%); filtered peak %.1f N at %.2f s; "
                "approach h %.3f m v %.3f m/s; sensor %.0f Pa vs rho g (h2 - 0.1) = %.0f Pa\n",
                h2, fm, thrust, 100 * (fm / thrust - 1), d.filtered_peak_force_N, d.time_of_filtered_peak_s,
                d.approach.depth_m, d.approach.velocity_ms, pm, rho * g * (h2 - 0.1));
    // the wall carries the bore's thrust (the design figure, the filtered peak, falls in the
    // plateau); shallow-water theory leaves out the run-up jet the impact sheds and the slowing
    // of the stream by the impact's pressure wave, which make the plateau's mean 10-13% lower
    // (printed above; docs/verification.md)
    EXPECT_NEAR(d.filtered_peak_force_N, thrust, 0.15 * thrust);
    EXPECT_GE(d.time_of_filtered_peak_s, 0.25);
    // the formulas take the stream as it comes
    EXPECT_NEAR(d.approach.depth_m, h1, 0.05 * h1);
    EXPECT_NEAR(d.approach.velocity_ms, u1, 0.05 * u1);
    // each formula's ratio SPH / formula is the theory's within the same 15%: hydrodynamic
    // a = 1.5 under-predicts this surge, Lichtenhahn k = 7 and Kwan (2012) are on the safe side
    ASSERT_EQ(d.formulas.size(), 4u);
    for (const auto& x : d.formulas) {
        const double theory = thrust / x.load.force_N;
        std::printf("surge: %-20s %.1f N, SPH / formula %.3f, theory %.3f\n", x.load.name.c_str(), x.load.force_N,
                    x.force_ratio, theory);
        EXPECT_NEAR(x.force_ratio, theory, 0.15 * theory) << x.load.name;
    }
    EXPECT_GT(d.formulas[0].force_ratio, 1.0);  // hydrodynamic
    EXPECT_LT(d.formulas[1].force_ratio, 1.0);  // hydrostatic-type
    EXPECT_LT(d.formulas[3].force_ratio, 1.0);  // Kwan
    // the sensor at mid-height of the standing water reads its hydrostatic pressure
    EXPECT_NEAR(pm, rho * g * (h2 - 0.1), 0.15 * rho * g * (h2 - 0.1));
}

TEST(Monitors, ForceOfASteadyJetOnAPlateIsRhoV2A) {
    // a 0.2 x 0.2 m bar of water at v = 1 m/s, without gravity, hits a plate square to it; while
    // it streams onto the plate the force is the momentum flux rho v^2 A (docs/analytic.md)
    const std::string text = R"([case]
name = "jet_on_plate"
[domain]
min = [-0.1, -0.5, -0.5]
max = [0.9, 0.7, 0.7]
outflow = true   # the sheet leaving the plate's edges goes out
[physics]
gravity = [0.0, 0.0, 0.0]
[material]
rho0 = 1000.0
rheology = "newtonian"
mu = 1.0e-3
[sound]
speed = 15.0
[numerics]
dp = 0.02
coef_h = 1.5
artificial_viscosity = 0.05
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.6, 0.2, 0.2]
velocity = [1.0, 0.0, 0.0]
[[wall]]
name = "plate"
min = [0.7, -0.2, -0.2]
max = [0.76, 0.4, 0.4]
face_normal = [1.0, 0.0, 0.0]
approach_section = "A"
[[section]]
name = "A"
line = [[0.5, -0.3], [0.5, 0.5]]
[loads]
filter_window = 0.4
hydrodynamic_a = 1.0
[monitors]
interval = 0.05
[output]
end_time = 0.7
interval = 0.7
snapshots = false
)";
    const CaseDefinition c = parse_case(text, "jet.toml");
    const std::string out = temp_dir("jet");
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const Series s = read_series_csv(out + "/structures.csv");
    const auto t = s.column(0), f = s.column("plate_Fn_N");
    // the front reaches the plate at 0.1 s, the tail at 0.7 s: steady in between, once the
    // stagnation zone has formed
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] > 0.3 + 1e-9 && t[k] <= 0.65 + 1e-9) {
            sum += f[k];
            ++n;
        }
    const double fm = sum / n, exact = 1000.0 * 1.0 * 1.0 * 0.2 * 0.2;
    std::printf("jet: mean F_n over (0.3, 0.65] s = %.2f N vs rho v^2 A = %.2f N (%+.1f%%)\n", fm, exact,
                100 * (fm / exact - 1));
    ASSERT_GE(n, 6);
    EXPECT_NEAR(fm, exact, 0.10 * exact);
    // the design figures: the force filtered over 0.4 s (the front's impact averaged out) peaks at the momentum flux, the approach
    // section 0.2 m upstream measures the bar (0.2 m deep, 0.2 m wide, 1 m/s), and the
    // hydrodynamic formula with a = 1 is the momentum flux rho v^2 h w itself
    const RunSummary j = read_run_summary(out + "/summary.json");
    ASSERT_EQ(j.structures.size(), 1u);
    ASSERT_TRUE(j.structures[0].design.has_value());
    const DesignLoadSummary& d = *j.structures[0].design;
    std::printf("jet: filtered peak %.2f N at %.2f s; approach h %.3f m, v %.3f m/s, w %.3f m; hydrodynamic %.2f N (ratio %.3f)\n",
                d.filtered_peak_force_N, d.time_of_filtered_peak_s, d.approach.depth_m, d.approach.velocity_ms,
                d.approach.width_m, d.formulas.at(0).load.force_N, d.formulas.at(0).force_ratio);
    EXPECT_NEAR(d.filtered_peak_force_N, exact, 0.15 * exact);
    // the bar's area 0.04 m2 (it thickens by a few % as it slows towards the plate), its depth
    // the largest over 3 dp of the line, its speed 1 m/s
    EXPECT_NEAR(d.approach.depth_m * d.approach.width_m, 0.04, 0.10 * 0.04);
    EXPECT_NEAR(d.approach.depth_m, 0.2, 0.15 * 0.2);
    EXPECT_NEAR(d.approach.velocity_ms, 1.0, 0.05);
    EXPECT_EQ(d.formulas.at(0).load.name, "hydrodynamic");
    EXPECT_NEAR(d.formulas.at(0).force_ratio, 1.0, 0.15);
}

TEST(Monitors, TerrainRunWritesEveryOutputOnTheDemGrid) {
    // a 30 m x 16 m plane sloping 20 degrees down to the east, a release block and a section
    Raster dem = grid(500000.0, 5000016.0, 30, 16, 1.0);
    for (int r = 0; r < dem.ny; ++r)
        for (int c = 0; c < dem.nx; ++c) dem.at(c, r) = 100.0 - std::tan(20.0 * M_PI / 180.0) * dem.centre_x(c) + 500000.0 * std::tan(20.0 * M_PI / 180.0);
    const std::string case_file = write_terrain_case("terrain_maps_case", dem, "plane.tif", R"([case]
name = "plane"
[terrain]
dem = "plane.tif"
aoi = [500001.0, 5000001.0, 500029.0, 5000015.0]
headroom = 6.0
[release]
polygon = [[500003.0, 5000005.0], [500008.0, 5000005.0], [500008.0, 5000011.0], [500003.0, 5000011.0]]
depth = 1.0
[[section]]
name = "S"
line = [[500012.0, 5000002.0], [500012.0, 5000014.0]]
[monitors]
protected_zone = [[500020.0, 5000001.0], [500029.0, 5000001.0], [500029.0, 5000015.0], [500020.0, 5000015.0]]
[material]
rho0 = 2000.0
rheology = "newtonian"
mu = 1.0
[numerics]
dp = 0.5
[output]
end_time = 0.3
interval = 0.3
snapshots = false
)");
    const CaseDefinition c = load_case(case_file);
    const std::string out = temp_dir("terrain_maps_run");
    ASSERT_TRUE(run_case(c, test::quiet(out)).ok);
    const RunSummary j = read_run_summary(out + "/summary.json");
    EXPECT_TRUE(j.monitor_interval_s.has_value());
    for (const auto* v : {&j.inundated_area_m2, &j.deposit_volume_m3, &j.max_deposit_depth_m, &j.max_front_velocity_ms,
                          &j.runout_m, &j.mass_error})
        EXPECT_TRUE(v->has_value());
    EXPECT_TRUE(j.intensity_area && j.protected_zone && j.maps);
    EXPECT_NEAR(*j.deposit_volume_m3, 30.0, 0.3);  // 5 x 6 x 1 m released, all still in the area
    EXPECT_LT(std::abs(*j.mass_error), 1e-6);
    for (const char* name : {"deposit_depth", "max_depth", "max_velocity", "max_pressure", "arrival_time", "inundation",
                             "intensity", "max_vh"}) {
        const Raster r = read_dem(out + "/maps/" + name + ".tif");
        EXPECT_TRUE(same_crs(r.crs_wkt, dem.crs_wkt)) << name;
        EXPECT_NEAR(r.dx, dem.dx, 1e-9) << name;
        EXPECT_NEAR(r.dy, dem.dy, 1e-9) << name;
        // the map grid is the DEM's: its corner lies on the DEM's cell corners
        const double fx = (r.x0 - dem.x0) / dem.dx, fy = (dem.y0 - r.y0) / dem.dy;
        EXPECT_NEAR(fx, std::round(fx), 1e-9) << name;
        EXPECT_NEAR(fy, std::round(fy), 1e-9) << name;
    }
    ASSERT_TRUE(fs::exists(out + "/" + kInundationPolygons));
    ASSERT_TRUE(fs::exists(out + "/" + kInundationGeoPackage));
    // run.h5: the series and the maps
    const auto mass = read_hdf5_dataset(out + "/run.h5", "/series/balance/fluid_mass_kg");
    EXPECT_NEAR(mass.front(), 30.0 / 0.125 * 2000.0 * 0.125, 1e-3);
    const Raster depth = read_dem(out + "/maps/max_depth.tif");
    EXPECT_EQ(read_hdf5_dataset(out + "/run.h5", "/maps/max_depth").size(), depth.z.size());
    // and the report renders
    const std::string html = write_run_report(out);
    EXPECT_TRUE(fs::exists(html));
    EXPECT_TRUE(fs::exists(out + "/report/map_deposit_depth.png"));
    EXPECT_TRUE(fs::exists(out + "/report/hydrographs.png"));
}
