// Friction on terrain: a cohesionless modified-HBP layer released on a planar slope DEM
// through the whole terrain pipeline (DEM -> columns -> terrain particles -> release).
//
// Reference (depth-averaged, docs/analytic.md §slope): with the Mohr-Coulomb yield of the law,
// tau_y = p+ sin(phi), the basal shear stress of a layer at rest is rho g H sin(theta) and its
// basal pressure rho g H cos(theta), so a layer holds while tan(theta) < sin(phi). Above, with
// the base yielded (m |gd| >> 1) and the viscous part negligible, the basal resistance of the
// whole layer is sin(phi) times its weight normal to the slope whatever its shape, and the
// centre of mass accelerates along the slope at
//     a = g (sin(theta) - cos(theta) sin(phi)).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include "test_support.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// The middle of the layer that the studies measure: the fluid at t = 0.2 s between these
// fractions of its extent along the slope and across it (the middle fifth along, two fifths across).
constexpr double kMiddleAlong = 0.4, kMiddleAcross = 0.3;

struct SlopeRun {
    double theta_deg, phi_deg, dp;
    int layers;      // release depth in particles (vertical)
    double length;   // of the release along the slope [m]
    double end_time;
    double width = 4.0;  // of the release across the slope [m]
    std::string bed = {};  // extra case text: a [basal_friction] table (none: the bulk rheology meets the terrain)
    std::string numerics = {};  // extra lines of the [numerics] table (e.g. boundary = "mdbc")
};

struct SlopeResult {
    std::vector<double> t, u;  // centre-of-mass velocity along the slope [m/s]
    std::vector<double> u_mid;  // mean velocity along the slope of the particles in the middle of
                                // the layer at t = 0.2 s (the middle fifth along, two fifths across)
    std::vector<double> umax;  // largest particle speed
    std::vector<double> p_ratio;  // normal force on the terrain / weight normal to the slope
    std::vector<double> mu_eff;   // tangential / normal force on the terrain
    int fluid = 0;
    // At the end: the middle particles by layer (their height above the lowest of them normal to
    // the slope, in particle spacings): mean velocity along the slope and mean pressure against
    // the overburden rho0 g cos(theta) (n_top - n), n_top half a spacing above the highest.
    struct Layer {
        int count = 0;
        double u = 0, p = 0, overburden = 0;
        double gd = 0;  // mean strain-rate magnitude of the last evaluation [1/s]
    };
    std::vector<Layer> profile;
};

// A plane falling along +x at theta, (length + 24 m) x 8 m, in EPSG:32633 (an ASCII grid, 0.25 m
// cells); the layer released over length x 4 m, 4 m below the top edge; sand-flume-like material
// (rho 2000, mu 0.02 Pa s, n 1.05, m 100 s, c 0): the viscous part is negligible.
std::string write_slope_case(const std::string& dir, const SlopeRun& r) {
    const double cell = 0.25, x0 = 500000.0, y0 = 4000000.0, rl = r.length, rw = r.width;
    const double L = rl + 24.0, W = rw + 4.0;
    const int nx = static_cast<int>(L / cell) + 1, ny = static_cast<int>(W / cell) + 1;
    {
        std::ofstream o(dir + "/plane.asc");
        o.precision(10);
        o << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << x0 - 0.5 * cell << "\nyllcorner " << y0 - 0.5 * cell
          << "\ncellsize " << cell << "\n";
        for (int j = 0; j < ny; ++j) {
            for (int i = 0; i < nx; ++i) o << 1000.0 - i * cell * std::tan(r.theta_deg * kDeg) << ' ';
            o << '\n';
        }
    }
    std::ostringstream c;
    c.precision(10);
    c << "[case]\nname = \"slope\"\n[terrain]\ndem = \"plane.asc\"\ncrs = \"EPSG:32633\"\naoi = [" << x0 + 0.5 << ", " << y0 + 0.5
      << ", " << x0 + L - 0.5 << ", " << y0 + W - 0.5 << "]\nheadroom = 10.0\n"
      << "[release]\npolygon = [[" << x0 + 4 << ", " << y0 + 2 << "], [" << x0 + 4 + rl << ", " << y0 + 2 << "], [" << x0 + 4 + rl
      << ", " << y0 + 2 + rw << "], [" << x0 + 4 << ", " << y0 + 2 + rw << "]]\ndepth = " << r.layers * r.dp << "\n"
      << "[material]\nrho0 = 2000.0\nrheology = \"modified_hbp\"\nmu = 0.02"
      << "\nn = 1.05\nm = 100.0\nphi_deg = " << r.phi_deg << "\nc = 0.0\n"
      << "[numerics]\ndp = " << r.dp << "\n" << r.numerics << "[output]\nend_time = " << r.end_time << "\n" << r.bed;
    std::ofstream(dir + "/slope.toml") << c.str();
    return dir + "/slope.toml";
}

SlopeResult run_slope(const SlopeRun& r) {
    const fs::path dir = fs::temp_directory_path() / ("debrisflow_slope_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const CaseDefinition c = load_case(write_slope_case(dir.string(), r));
    auto s = test::make_solver(c);
    const double th = r.theta_deg * kDeg;
    SlopeResult out;
    double next = 0.0;
    const double every = 0.05;
    std::unordered_set<std::uint32_t> middle;
    const ParticleSet& ps = s->particles();
    const auto& g = c.solver.gravity;
    const double g_norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    // a particle's velocity along the slope and its height normal to it (up to a constant)
    auto along = [&](std::size_t i) { return ps.vx[i] * std::cos(th) - ps.vz[i] * std::sin(th); };
    auto normal = [&](std::size_t i) { return ps.x[i] * std::sin(th) + ps.z[i] * std::cos(th); };
    auto in_middle = [&](std::size_t i) { return ps.kind[i] == Kind::Fluid && middle.count(ps.id[i]) > 0; };
    // a progress line every simulated second: the strict viscous limit's cases run for hours
    const auto wall0 = std::chrono::steady_clock::now();
    double next_progress = 1.0;
    while (s->time() < r.end_time) {
        s->step();
        if (s->time() >= next_progress) {
            next_progress += 1.0;
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
            std::printf("  %d layers: t = %.2f / %.2f s, %llu steps, dt = %.3g s, %.0f s wall, middle %.2f mm/s\n", r.layers,
                        s->time(), r.end_time, static_cast<unsigned long long>(s->step_count()), s->dt(), wall,
                        out.u_mid.empty() ? 0.0 : 1e3 * out.u_mid.back());
            std::fflush(stdout);
        }
        if (s->time() + 1e-9 < next) continue;
        next += every;
        double m = 0, mu = 0, umax = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.kind[i] != Kind::Fluid) continue;
            m += ps.mass[i];
            mu += ps.mass[i] * along(i);
            umax = std::max(umax, std::sqrt(double(ps.vx[i]) * ps.vx[i] + double(ps.vy[i]) * ps.vy[i] + double(ps.vz[i]) * ps.vz[i]));
        }
        if (middle.empty() && s->time() >= 0.2) {
            double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
            for (std::size_t i = 0; i < ps.size(); ++i)
                if (ps.kind[i] == Kind::Fluid) {
                    xlo = std::min(xlo, double(ps.x[i])); xhi = std::max(xhi, double(ps.x[i]));
                    ylo = std::min(ylo, double(ps.y[i])); yhi = std::max(yhi, double(ps.y[i]));
                }
            for (std::size_t i = 0; i < ps.size(); ++i) {
                const double fx = (ps.x[i] - xlo) / (xhi - xlo), fy = (ps.y[i] - ylo) / (yhi - ylo);
                if (ps.kind[i] == Kind::Fluid && fx > kMiddleAlong && fx < 1.0 - kMiddleAlong && fy > kMiddleAcross &&
                    fy < 1.0 - kMiddleAcross) middle.insert(ps.id[i]);
            }
        }
        double um = 0;
        int nm = 0;
        for (std::size_t i = 0; i < ps.size() && !middle.empty(); ++i)
            if (in_middle(i)) {
                um += along(i);
                ++nm;
            }
        out.t.push_back(s->time());
        out.u.push_back(mu / m);
        out.u_mid.push_back(nm ? um / nm : 0.0);
        out.umax.push_back(umax);
        // force of the fluid on the terrain (body 0): its normal part against the layer's weight
        // normal to the slope, its tangential part against the normal part
        const auto& f = s->body_forces()[0];
        const double fn = -(f[0] * std::sin(th) + f[2] * std::cos(th)), ft = f[0] * std::cos(th) - f[2] * std::sin(th);
        out.p_ratio.push_back(fn / (m * g_norm * std::cos(th)));
        out.mu_eff.push_back(ft / fn);
        out.fluid = static_cast<int>(ps.count(Kind::Fluid));
    }
    // the middle by layer at the end
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (in_middle(i)) {
            lo = std::min(lo, normal(i));
            hi = std::max(hi, normal(i));
        }
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (!in_middle(i)) continue;
        const auto k = static_cast<std::size_t>(std::lround((normal(i) - lo) / r.dp));
        if (out.profile.size() <= k) out.profile.resize(k + 1);
        auto& l = out.profile[k];
        l.count += 1;
        l.u += along(i);
        l.p += ps.p[i];
        l.gd += s->strain_rate()[i];
        l.overburden += c.solver.rho0 * g_norm * std::cos(th) * (hi + 0.5 * r.dp - normal(i));
    }
    for (auto& l : out.profile)
        if (l.count) {
            l.u /= l.count;
            l.p /= l.count;
            l.gd /= l.count;
            l.overburden /= l.count;
        }
    fs::remove_all(dir);
    return out;
}

// Least-squares slope of u(t) over [t0, t1].
double fitted_acceleration(const std::vector<double>& t, const std::vector<double>& u, double t0, double t1) {
    double n = 0, st = 0, su = 0, stt = 0, stu = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (t[k] < t0 || t[k] > t1) continue;
        n += 1; st += t[k]; su += u[k]; stt += t[k] * t[k]; stu += t[k] * u[k];
    }
    return (n * stu - st * su) / (n * stt - st * st);
}

}  // namespace

TEST(SlopeFriction, AboveTheThresholdTheLayerAcceleratesAtTheCoulombRate) {
    // phi = 20 deg: the threshold is atan(sin 20 deg) = 18.9 deg. The release is 20 m x 16 m, wide
    // and long against its depth (0.6-2.4 m), so that its middle shears as on an infinite slope;
    // dp = 0.2 m. The reference is for that middle: the particles there at t = 0.2 s, their mean
    // velocity fitted over 0.25-1.0 s. The whole layer's centre of mass is printed beside it: its
    // edges spread and slump, and where the bed is not in simple shear the law's yield |tau| =
    // p sin(phi) gives a bed friction below sin(phi) (docs/analytic.md 7.2).
    const double g = 9.81, phi = 20.0;
    int failures = 0;
    for (double theta : {25.0, 30.0})
        for (int layers : {3, 6, 12}) {
            // with the bulk law at the bed (law = "rheology"); without it (the bulk rheology
            // meeting the terrain's no-slip particles) the 12-layer layer at 25 deg is 12.4%
            // fast (docs/verification.md)
            SlopeRun run{theta, phi, 0.2, layers, 20.0, 1.0, 16.0};
            run.bed = "[basal_friction]\nlaw = \"rheology\"\n";
            const SlopeResult res = run_slope(run);
            const double a_ref = g * (std::sin(theta * kDeg) - std::cos(theta * kDeg) * std::sin(phi * kDeg));
            const double a_mid = fitted_acceleration(res.t, res.u_mid, 0.25, 1.0);
            const double a_cm = fitted_acceleration(res.t, res.u, 0.25, 1.0);
            double tn = 0;  // mean bed friction coefficient of the whole layer over the window
            int n = 0;
            for (std::size_t k = 0; k < res.t.size(); ++k)
                if (res.t[k] >= 0.25) { tn += res.mu_eff[k]; ++n; }
            std::printf("slope %.0f deg, %2d layers: middle %.3f m/s2 against %.3f (%+.1f%%); whole layer %.3f (%+.0f%%), "
                        "bed T/N %.3f against sin(phi) %.3f; frictionless %.3f\n",
                        theta, layers, a_mid, a_ref, 100 * (a_mid / a_ref - 1), a_cm, 100 * (a_cm / a_ref - 1), tn / n,
                        std::sin(phi * kDeg), g * std::sin(theta * kDeg));
            EXPECT_NEAR(a_mid, a_ref, 0.1 * a_ref) << theta << " deg, " << layers << " layers";
            failures += std::abs(a_mid - a_ref) > 0.1 * a_ref;
        }
    std::printf("%d of 6 outside 10%%\n", failures);
}

// Above the threshold with the shear stress solved implicitly (docs/model.md §9.6) and the bulk
// law meeting the terrain (no [basal_friction]: the sliding base's velocity kink is in the bulk
// law's odd-even term, which held a box layer back by 57% on the whole mu_eff): 30 deg, 3 and 6
// layers, the walls at rest and mirrored, the middle within 10% of the plug's rate as above.
namespace {
// A 20 m x 16 m release at 30 deg, phi = 20 deg: the middle's acceleration within 10% of the
// plug's g (sin(theta) - cos(theta) sin(phi)), fitted over 0.25-1.0 s as above.
void expect_the_coulomb_rate(int layers, const std::string& bed, const std::string& numerics, const std::string& what) {
    const double g = 9.81, phi = 20.0, theta = 30.0;
    SlopeRun run{theta, phi, 0.2, layers, 20.0, 1.0, 16.0};
    run.bed = bed;
    run.numerics = numerics;
    const SlopeResult res = run_slope(run);
    const double a_ref = g * (std::sin(theta * kDeg) - std::cos(theta * kDeg) * std::sin(phi * kDeg));
    const double a_mid = fitted_acceleration(res.t, res.u_mid, 0.25, 1.0);
    std::printf("%s, slope %.0f deg, %d layers: middle %.3f m/s2 against %.3f (%+.1f%%)\n", what.c_str(), theta, layers, a_mid,
                a_ref, 100 * (a_mid / a_ref - 1));
    EXPECT_NEAR(a_mid, a_ref, 0.1 * a_ref) << what << ", " << layers << " layers";
}

std::string implicit_with(const std::string& walls) {
    return "viscous_integration = \"implicit\"\nwall_velocity = \"" + walls + "\"\n";
}
}  // namespace

TEST(SlopeFriction, AboveTheThresholdSolvedImplicitlyTheLayerAcceleratesAtTheCoulombRate) {
    for (const char* walls : {"at_rest", "mirrored"})  // wall_velocity, docs/model.md §8.1b
        for (int layers : {3, 6})
            expect_the_coulomb_rate(layers, "", implicit_with(walls),
                                    std::string("implicit, walls ") + walls + ", bulk law on the terrain");
}

// The thinnest layers, 1 and 2 particles deep, above the threshold: the default scheme with the
// bulk law at the bed (as the first test) and the implicit solve under mirrored walls.
TEST(SlopeFriction, AboveTheThresholdThinLayersAccelerateAtTheCoulombRate) {
    for (int layers : {1, 2}) {
        expect_the_coulomb_rate(layers, "[basal_friction]\nlaw = \"rheology\"\n", "", "explicit, the bulk law at the bed");
        expect_the_coulomb_rate(layers, "", implicit_with("mirrored"), "implicit, walls mirrored, bulk law on the terrain");
    }
}

// 10 deg with phi = 20 deg (threshold 18.9 deg), a release at least 8 m x 16 m. The regularised law
// itself creeps below its yield: it holds the layer's shear stress, a fraction
// r = tan(theta)/sin(phi) of the yield at every depth, at the strain rate
// gd = -ln(1 - r)/m, so the layer's mean velocity is u_law = gd H_n / 2 (H_n the depth normal
// to the slope; docs/analytic.md 7.2): 2.1, 4.3 and 8.6 mm/s at 3, 6 and 12 particles with
// m = 100 s. The middle of the layer (its particles at t = 0.2 s) after the release's own
// slump: at 5 s no faster than 1.5 u_law, and not faster than at 4 s. With the bulk rheology
// meeting the terrain; `numerics`: extra lines of the case's [numerics] table.
//
// The release's vertical ends slump until the free surface nowhere stands steeper than the
// law's threshold theta_c = atan(sin(phi)) (tan(theta_c) = sin(phi): the shear stress
// rho g z sin(theta) against the yield rho g z cos(theta) sin(phi)). By area balance the
// downslope end's surface, at theta_c - theta to the bed, takes a length H / (2 tan(theta_c -
// theta)) of the release (H its depth), the sides H / (2 tan(theta_c)): 1.9, 3.8 and 7.7 m
// downslope, 0.9, 1.8 and 3.5 m at the sides at 3, 6 and 12 layers. The middle (from
// kMiddleAlong of the length and kMiddleAcross of the width) lies outside both where the release
// is at least 1/kMiddleAlong and 1/kMiddleAcross times as long and wide: 8 x 16 m, 9.6 x 16 m and
// 19.2 x 16 m. (At 8 m the 12-layer middle is
// inside the slump: under the strict limit it ran at 160 and 329 mm/s at 1 and 2 s,
// docs/verification.md.)
namespace {
SlopeRun creep_run(double theta, double phi, double dp, int layers) {
    const double theta_c = std::atan(std::sin(phi * kDeg)), h = layers * dp;
    EXPECT_LT(theta * kDeg, theta_c) << "the slump's reach is for slopes below the threshold";
    const double end = h / (2.0 * std::tan(theta_c - theta * kDeg)), side = h / (2.0 * std::tan(theta_c));
    return SlopeRun{theta, phi, dp, layers, std::max(8.0, end / kMiddleAlong), 5.0, std::max(16.0, side / kMiddleAcross)};
}

void expect_creep_within_the_law(const std::string& numerics, const std::vector<int>& depths = {3, 6, 12}) {
    const double theta = 10.0, phi = 20.0, dp = 0.2, m = 100.0;
    const double r = std::tan(theta * kDeg) / std::sin(phi * kDeg), gd = -std::log(1.0 - r) / m;
    for (int layers : depths) {
        SlopeRun run = creep_run(theta, phi, dp, layers);
        run.numerics = numerics;
        std::printf("slope 10 deg, %2d layers: release %.1f m x %.1f m\n", layers, run.length, run.width);
        const SlopeResult res = run_slope(run);
        auto at = [&](const std::vector<double>& v, double t) {
            std::size_t k = 0;
            while (k + 1 < res.t.size() && res.t[k] < t) ++k;
            return v[k];
        };
        const double u_law = 0.5 * gd * layers * dp * std::cos(theta * kDeg);
        const double u4 = at(res.u_mid, 4.0), u5 = at(res.u_mid, 5.0);
        std::printf("slope 10 deg, %2d layers: middle %.2f mm/s at 4 s, %.2f mm/s at 5 s against the law's creep %.2f mm/s "
                    "(%.1fx); whole layer %.2f mm/s, largest particle speed %.3f m/s at 5 s\n",
                    layers, 1e3 * u4, 1e3 * u5, 1e3 * u_law, u5 / u_law, 1e3 * res.u.back(), at(res.umax, 5.0));
        std::printf("  the middle at 5 s, from the bed up (layer: velocity along the slope, pressure / overburden, "
                    "mean |gd|):");
        for (std::size_t k = 0; k < res.profile.size(); ++k)
            if (res.profile[k].count)
                std::printf(" %zu: %.2f mm/s %.2f %.4f/s;", k, 1e3 * res.profile[k].u, res.profile[k].p / res.profile[k].overburden,
                            res.profile[k].gd);
        std::printf(" the law's: %.2f mm/s per layer up, |gd| %.4f/s\n", 1e3 * gd * dp * std::cos(theta * kDeg), gd);
        EXPECT_LT(u5, 1.5 * u_law) << layers << " layers";
        EXPECT_LE(u5, u4 * 1.05) << layers << " layers";
    }
}
}  // namespace

// The dynamic boundary (the default); the bulk law at the bed creeps faster still (3 layers:
// 9.3 mm/s, 4.3x; docs/verification.md).
TEST(SlopeFriction, BelowTheThresholdTheLayerCreepsNoFasterThanTheLawAllows) { expect_creep_within_the_law(""); }

// The same under the modified dynamic boundary (docs/model.md §8.1a).
TEST(SlopeFriction, BelowTheThresholdUnderMdbcTheLayerCreepsNoFasterThanTheLawAllows) {
    expect_creep_within_the_law("boundary = \"mdbc\"\n");
}

// The same with the time step inside the explicit limit of the full apparent viscosity
// (`viscous_limit = "apparent"`): the yield at rest, 38x / 54x / 77x stiffer than the acoustic
// step at 3 / 6 / 12 layers (docs/model.md §6.7), is integrated stably, at that many more steps.
// Hours each: one at a time, e.g. --gtest_filter='*StrictViscousLimit*/Layers6' (94 min on one
// core; 2026-12-22, on the 8 m release then: 5.79 mm/s at 4 and 5 s against the law's 4.28,
// 1.35x). Layers12 on its 19.2 m release: about 7 h on 2 cores, not run yet. docs/verification.md.
class StrictViscousLimit : public ::testing::TestWithParam<int> {};

TEST_P(StrictViscousLimit, BelowTheThresholdTheLayerCreepsNoFasterThanTheLawAllows) {
    expect_creep_within_the_law("viscous_limit = \"apparent\"\n", {GetParam()});
}

INSTANTIATE_TEST_SUITE_P(SlopeFriction, StrictViscousLimit, ::testing::Values(3, 6, 12),
                         [](const ::testing::TestParamInfo<int>& p) { return "Layers" + std::to_string(p.param); });

// The same at the default step with the shear stress solved implicitly
// (`viscous_integration = "implicit"`, docs/model.md §9.6). 2026-12-24, 2 threads: Layers3 passes
// (3.10 mm/s at 4 and 5 s, 1.45x the law, 293 s); Layers6 fails at 1.7x, steady (7.28 / 7.25
// mm/s, 869 s); Layers12 not run yet. docs/verification.md.
class ImplicitViscosity : public ::testing::TestWithParam<int> {};

TEST_P(ImplicitViscosity, BelowTheThresholdTheLayerCreepsNoFasterThanTheLawAllows) {
    expect_creep_within_the_law("viscous_integration = \"implicit\"\n", {GetParam()});
}

INSTANTIATE_TEST_SUITE_P(SlopeFriction, ImplicitViscosity, ::testing::Values(3, 6, 12),
                         [](const ::testing::TestParamInfo<int>& p) { return "Layers" + std::to_string(p.param); });

// The same with the walls taking the mirror image of the fluid's velocity in the viscous terms
// (`wall_velocity = "mirrored"`, docs/model.md §8.1b): the no-slip plane on the terrain's
// surface, half a spacing above the particles on the DEM, where the law's closed form puts it.
// 2026-12-24, 2 threads: Layers3 0.95x (2.03 mm/s at 4 and 5 s, 363 s), Layers6 1.37x (5.86 /
// 5.85 mm/s, 1,367 s); 2026-12-25, Layers12 fails: 44.0 / 58.0 mm/s at 4 / 5 s (6.8x, growing;
// 11.8, 15.1, 24.7 at 1-3 s), its layers 8-10 from the bed sliding at 120-190 mm/s at 0.49-0.66 of
// the overburden over a lower part creeping at 1.9-4.8x the law's rate (7,321 s); on a 28.8 x 16 m
// release (a scratch run to 2.5 s) the 12-layer middle runs at 1.23x, 1.37x and 1.48x at 1, 2 and
// 2.5 s, still growing: the downslope end's failure retrogresses at about 1.6 m/s, so a longer
// release delays it but does not remove it. On a 16 x 8 m release (a scratch run) the 6-layer
// middle runs at 1.15x: the rest of the 9.6 m release's excess is its ends'. The thinnest layers,
// 1 and 2 particles deep, hold too (a scratch run on 8 x 8 m: 1.12x and 0.90x the law; at rest,
// the default, 5.8x and 2.5x). Why 12 layers fail (2026-12-25, scratch runs of the stress): the
// block spreads across from its free sides and thins, so its pressure is the overburden less the
// law's compressive deviatoric stress (vertical equilibrium holds to 0.6%), and its ends pull the
// middle along; twice the width (32 m) halves the early excess. docs/verification.md.
class MirroredWalls : public ::testing::TestWithParam<int> {};

TEST_P(MirroredWalls, BelowTheThresholdTheLayerCreepsNoFasterThanTheLawAllows) {
    expect_creep_within_the_law("viscous_integration = \"implicit\"\nwall_velocity = \"mirrored\"\n", {GetParam()});
}

INSTANTIATE_TEST_SUITE_P(SlopeFriction, MirroredWalls, ::testing::Values(1, 2, 3, 6, 12),
                         [](const ::testing::TestParamInfo<int>& p) { return "Layers" + std::to_string(p.param); });
