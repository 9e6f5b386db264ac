// Conservation laws: mass exactly, momentum in a closed periodic box (pair forces are equal and
// opposite), and the behaviour of a run that goes unstable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "debrisflow/core/parallel.hpp"
#include "debrisflow/scenarios/run_case.hpp"
#include "debrisflow/reporting/run_summary.hpp"
#include "test_support.hpp"

using namespace debrisflow;

namespace {

const char* kPeriodicBox = R"(
[domain]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
periodic = ["x", "y", "z"]
[physics]
gravity = [0.0, 0.0, 0.0]
[material]
rho0 = 1000.0
rheology = "modified_hbp"
mu = 0.5
n = 1.05
m = 10.0
phi_deg = 30.0
c = 50.0
[sound]
speed = 20.0
[numerics]
dp = 0.01
coef_h = 1.5
artificial_viscosity = 0.05
density_diffusion = "molteni"
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
velocity = [0.3, -0.2, 0.1]
[output]
end_time = 0.1
)";

}  // namespace

TEST(Conservation, MassExactAndMomentumInPeriodicBox) {
    // under both integrators, and with the shear stress explicit and solved implicitly
    for (const auto& [integrator, viscous] :
         {std::pair{Integrator::Symplectic, ViscousIntegration::Explicit}, std::pair{Integrator::Leapfrog, ViscousIntegration::Explicit},
          std::pair{Integrator::Symplectic, ViscousIntegration::Implicit}, std::pair{Integrator::Leapfrog, ViscousIntegration::Implicit}}) {
        SCOPED_TRACE(test::name(integrator) + ", " + viscous_integrations().name_of(viscous));
        CaseDefinition c = parse_case(kPeriodicBox, "periodic_box.toml");
        c.solver.numerics.integrator = integrator;
        c.solver.numerics.viscous_integration = viscous;
        ParticleSet ps = build_particles(c);
        // a shear wave on top of the drift, so the box is not in uniform motion
        for (std::size_t i = 0; i < ps.size(); ++i) {
            ps.vx[i] += static_cast<Real>(0.5 * std::sin(2 * M_PI * ps.z[i] / 0.1));
            ps.vz[i] += static_cast<Real>(0.4 * std::cos(2 * M_PI * ps.x[i] / 0.1));
        }
        Solver s(c.solver, ps, 0);
        const Diagnostics d0 = s.diagnostics();
        double scale = 0.0;  // sum m |u|: the size of the momentum roundoff can be measured against
        for (std::size_t i = 0; i < ps.size(); ++i)
            scale += ps.mass[i] * std::sqrt(double(ps.vx[i]) * ps.vx[i] + double(ps.vy[i]) * ps.vy[i] + double(ps.vz[i]) * ps.vz[i]);
        test::run_until(s, 0.03);
        const Diagnostics d1 = s.diagnostics();
        EXPECT_EQ(d1.fluid_mass, d0.fluid_mass);  // particle masses never change: exact
        EXPECT_EQ(s.particles().size(), ps.size());
        double err = 0.0;
        for (int a = 0; a < 3; ++a) err = std::max(err, std::abs(d1.momentum[a] - d0.momentum[a]));
        std::printf("periodic box (%s, %s) after %zu steps: momentum drift %.3e kg m/s against sum m|u| = %.3e (%.1e); "
                    "kinetic energy %.4f -> %.4f J\n",
                    test::name(integrator).c_str(), viscous_integrations().name_of(viscous).c_str(), s.step_count(), err, scale, err / scale, d0.kinetic_energy, d1.kinetic_energy);
        EXPECT_LT(err, 1e-5 * scale);
        EXPECT_LT(d1.kinetic_energy, d0.kinetic_energy);  // viscous: energy only dissipates
    }
}

// What a run reports of the fluid's compressibility (Solver::density_deviation_detail(), the
// progress lines and summary.json): the largest |rho/rho0 - 1| with its sign and place, and the
// 99th percentile, against the same figures taken by sorting densities set by hand.
TEST(Conservation, TheDensityDeviationsLargestAndPercentileAreThoseOfTheParticles) {
    CaseDefinition c = parse_case(kPeriodicBox, "periodic_box.toml");
    ParticleSet ps = build_particles(c);
    const double rho0 = c.solver.rho0;
    std::vector<double> dev;
    std::size_t stretched = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        dev.push_back(0.04 * std::sin(0.7548776662 * double(i) * double(i)));  // spread over +-4%, no order
        if (i == ps.size() / 3) {
            dev.back() = -0.17;  // one particle in tension
            stretched = i;
        }
        ps.rho[i] = static_cast<Real>(rho0 * (1.0 + dev.back()));
    }
    std::vector<double> expected;
    for (std::size_t i = 0; i < ps.size(); ++i) expected.push_back(std::abs(double(ps.rho[i]) / rho0 - 1.0));
    std::sort(expected.begin(), expected.end());
    const double p99 = expected[static_cast<std::size_t>(std::ceil(0.99 * double(expected.size()))) - 1];
    Solver s(c.solver, ps, 0);
    const DensityDeviation d = s.density_deviation_detail();
    std::printf("%zu particles: largest %.6f (signed %+.6f), 99th percentile %.6f against %.6f by sorting\n", ps.size(), d.largest,
                d.at_largest, d.p99, p99);
    EXPECT_NEAR(d.at_largest, double(ps.rho[stretched]) / rho0 - 1.0, 1e-12);
    EXPECT_NEAR(d.largest, expected.back(), 1e-12);
    EXPECT_NEAR(d.where[0], ps.x[stretched], 1e-6);
    EXPECT_NEAR(d.where[1], ps.y[stretched], 1e-6);
    EXPECT_NEAR(d.where[2], ps.z[stretched], 1e-6);
    EXPECT_NEAR(d.p99, p99, 1e-12);
    EXPECT_GT(d.p99, 0.035);  // the spread's, not the one stretched particle's
    EXPECT_LT(d.p99, 0.0401);
}

TEST(Conservation, ResultsAreIdenticalForAFixedThreadCount) {
    CaseDefinition c = parse_case(kPeriodicBox, "periodic_box.toml");
    auto run = [&]() {
        auto s = test::make_solver(c);
        test::run_until(*s, 0.02);
        return s->particles();
    };
    const ParticleSet a = run(), b = run();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.id[i], b.id[i]);
        ASSERT_EQ(a.x[i], b.x[i]);
        ASSERT_EQ(a.vz[i], b.vz[i]);
    }
}

namespace {
// c run to t_end on 1 and 2 threads: the particles' ids, positions, velocities and densities bit
// for bit equal.
void expect_same_on_one_and_two_threads(const CaseDefinition& c, double t_end) {
    auto run = [&](int threads) {
        set_thread_count(threads);
        auto s = test::make_solver(c);
        test::run_until(*s, t_end);
        return s->particles();
    };
    const ParticleSet a = run(1), b = run(2);
    set_thread_count(0);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.id[i], b.id[i]);
        ASSERT_EQ(a.x[i], b.x[i]);
        ASSERT_EQ(a.vx[i], b.vx[i]);
        ASSERT_EQ(a.vz[i], b.vz[i]);
        ASSERT_EQ(a.rho[i], b.rho[i]);
    }
}
}  // namespace

TEST(Conservation, ResultsDoNotDependOnTheThreadCount) {
    // pair sums follow a fixed slab order (solver.cpp), and the implicit solve's sums fixed blocks
    // (parallel_sum), so 1 and 2 threads agree bit for bit
    for (const ViscousIntegration viscous : {ViscousIntegration::Explicit, ViscousIntegration::Implicit}) {
        SCOPED_TRACE(viscous_integrations().name_of(viscous));
        CaseDefinition c = parse_case(kPeriodicBox, "periodic_box.toml");
        c.solver.numerics.viscous_integration = viscous;
        expect_same_on_one_and_two_threads(c, 0.01);
    }
}

// The same with walls to mirror (wall_velocity = "mirrored", docs/model.md §8.1b): the box layer
// of bed_rheology_slope.toml, its bulk law on the floor, tilted by 10 deg, under both integrators:
// the ghosts' weights are summed per copy in a fixed order and BiCGSTAB's dots by parallel_sum.
TEST(Conservation, MirroredWallsResultsDoNotDependOnTheThreadCount) {
    std::string text = test::read_file(test::sample("verification/bed_rheology_slope.toml"));
    const std::string bed = "[basal_friction]\nlaw = \"rheology\"\nbodies = [\"bed\"]\n";
    ASSERT_NE(text.find(bed), std::string::npos);
    text.erase(text.find(bed), bed.size());
    for (const Integrator integrator : test::kIntegrators) {
        SCOPED_TRACE(test::name(integrator));
        CaseDefinition c = parse_case(text, test::sample("verification/bed_rheology_slope.toml"),
                                      {test::gravity_tilted(10.0), "numerics.viscous_integration=\"implicit\"",
                                       "numerics.wall_velocity=\"mirrored\""});
        c.solver.numerics.integrator = integrator;
        expect_same_on_one_and_two_threads(c, 0.05);
    }
}

TEST(Instability, LeavingTheDomainStopsWithStepTimeAndParticleAndKeepsTheLastGoodState) {
    std::string text = kPeriodicBox;
    // non-periodic along x, fluid shot at 50 m/s towards the domain edge
    auto replace = [&](const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
    };
    replace("periodic = [\"x\", \"y\", \"z\"]", "periodic = [\"y\", \"z\"]");
    replace("max = [0.1, 0.1, 0.1]\nvelocity = [0.3, -0.2, 0.1]", "max = [0.05, 0.1, 0.1]\nvelocity = [50.0, 0.0, 0.0]");
    CaseDefinition c = parse_case(text, "runaway.toml");
    c.solver.numerics.max_mach = 0;  // (Mach 2.5: the speed limit off, this test is about leaving the domain)
    const std::string out = (std::filesystem::temp_directory_path() / "debrisflow_runaway").string();
    std::filesystem::remove_all(out);
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.error.find("left the domain along x"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("step"), std::string::npos);
    EXPECT_NE(r.error.find("particle"), std::string::npos);
    EXPECT_EQ(read_run_summary(out + "/summary.json").status, "unstable");
    EXPECT_TRUE(std::filesystem::exists(out + "/particles.pvd"));
    EXPECT_TRUE(std::filesystem::exists(out + "/timeseries.csv"));
    EXPECT_FALSE(std::filesystem::exists(out + "/timeseries.csv.tmp"));
}

TEST(Conservation, OutflowRemovesWhatLeavesAnOpenDomainAndCountsItsMass) {
    // the same runaway block, with an open domain: the particles that leave are removed and
    // fluid mass + outflow mass stays the initial mass (exactly: masses are summed the same way)
    std::string text = kPeriodicBox;
    auto replace = [&](const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
    };
    replace("periodic = [\"x\", \"y\", \"z\"]", "periodic = [\"y\", \"z\"]");
    replace("max = [0.1, 0.1, 0.1]\nvelocity = [0.3, -0.2, 0.1]", "max = [0.05, 0.1, 0.1]\nvelocity = [50.0, 0.0, 0.0]");
    CaseDefinition c = parse_case(text, "runaway.toml");
    c.solver.domain.outflow = true;
    c.solver.numerics.max_mach = 0;  // (Mach 2.5, as above)
    auto s = test::make_solver(c);
    const double m0 = s->diagnostics().fluid_mass;
    const std::size_t n0 = s->fluid_count();
    for (int k = 0; k < 400 && s->fluid_count() == n0; ++k) s->step();
    for (int k = 0; k < 20; ++k) s->step();  // and runs on: leaving is not an instability here
    ASSERT_LT(s->fluid_count(), n0) << "nothing left the domain";
    EXPECT_GT(s->outflow_mass(), 0.0);
    EXPECT_NEAR(s->diagnostics().fluid_mass + s->outflow_mass(), m0, 1e-9 * m0);
    for (std::size_t i = 0; i < s->particles().size(); ++i)
        if (s->particles().kind[i] == Kind::Fluid) {
            EXPECT_GE(s->particles().x[i], c.solver.domain.lo[0] - 0.1);
            EXPECT_LE(s->particles().x[i], c.solver.domain.hi[0] + 0.1);
        }
}

// A flow faster than the sound speed (1% of the debris above numerics.max_mach Cs, default 1)
// stops the run as unstable with a message that names the Mach number, the speeds and the remedy; it ran to its
// end "completed" before, with a warning. The periodic box at 30 m/s against Cs = 20 m/s.
TEST(Instability, ASupersonicRunStopsNamingTheMachNumberAndTheRemedy) {
    std::string text = kPeriodicBox;
    text.replace(text.find("velocity = [0.3, -0.2, 0.1]"), 27, "velocity = [30.0, 0.0, 0.0]");
    CaseDefinition c = parse_case(text, "supersonic.toml");
    const std::string out = (std::filesystem::temp_directory_path() / "debrisflow_supersonic").string();
    std::filesystem::remove_all(out);
    const RunResult r = run_case(c, test::quiet(out));
    ASSERT_FALSE(r.ok);
    EXPECT_FALSE(r.interrupted);
    EXPECT_EQ(r.steps, 1u);
    EXPECT_NE(r.error.find("supersonic run at step 1"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("reached Mach 1.5"), std::string::npos) << r.error;  // 30 / 20 (to 2 digits)
    EXPECT_NE(r.error.find("against Cs = 20 m/s"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("[sound] u_max"), std::string::npos) << r.error;
    EXPECT_EQ(read_run_summary(out + "/summary.json").status, "unstable");
    EXPECT_TRUE(std::filesystem::exists(out + "/particles.pvd"));  // its state is kept
    // numerics.max_mach = 0 lifts the limit: the same run goes on (with the Mach warning)
    CaseDefinition off = parse_case(text, "supersonic.toml", {"numerics.max_mach=0", "output.end_time=0.002"});
    const RunResult on = run_case(off, test::quiet(out + "_off"));
    EXPECT_TRUE(on.ok) << on.error;
    EXPECT_GT(on.steps, 1u);
    // a limit below the flow's 1.5 stops it; one above lets it run
    EXPECT_FALSE(run_case(parse_case(text, "supersonic.toml", {"numerics.max_mach=1.4", "output.end_time=0.002"}),
                          test::quiet(out + "_14")).ok);
    EXPECT_TRUE(run_case(parse_case(text, "supersonic.toml", {"numerics.max_mach=1.6", "output.end_time=0.002"}),
                         test::quiet(out + "_16")).ok);
    // the flow, not a splash: one particle in 1000 at 30 m/s (a particle flung out of an impact)
    // runs on; 20 in 1000 (2%, over the 1% the limit counts) stop the run
    auto with_jet = [&](const std::string& max) {
        std::string t = kPeriodicBox;
        t.replace(t.find("[[fluid]]"), 9, "[[fluid]]\nmin = [0.0, 0.0, 0.0]\nmax = " + max + "\nvelocity = [30.0, 0.0, 0.0]\n[[fluid]]");
        return parse_case(t, "jet.toml", {"output.end_time=0.002"});
    };
    const RunResult one = run_case(with_jet("[0.01, 0.01, 0.01]"), test::quiet(out + "_one"));
    EXPECT_TRUE(one.ok) << one.error;
    const RunResult twenty = run_case(with_jet("[0.02, 0.01, 0.1]"), test::quiet(out + "_twenty"));
    EXPECT_FALSE(twenty.ok);
    EXPECT_NE(twenty.error.find("supersonic run at step 1"), std::string::npos) << twenty.error;
}

TEST(Instability, TimeStepBelowDtMinIsReported) {
    std::string text = kPeriodicBox;
    text.replace(text.find("dp = 0.01\n"), 10, "dp = 0.01\ndt_min = 0.005\n");
    CaseDefinition c = parse_case(text, "tiny_dt.toml");
    auto s = test::make_solver(c);
    try {
        s->step();
        FAIL() << "expected a SimulationError";
    } catch (const SimulationError& e) {
        EXPECT_NE(std::string(e.what()).find("below dt_min"), std::string::npos) << e.what();
        EXPECT_EQ(e.step, 1u);
        // the message names the limit and the particle that set the step: at rest in a box the
        // acoustic limit, cfl h / (Cs + |u|), of a fluid particle
        const std::string what = e.what();
        EXPECT_NE(what.find("the smallest limit is the acoustic limit"), std::string::npos) << what;
        EXPECT_NE(what.find("set by particle "), std::string::npos) << what;
        EXPECT_NE(e.particle, UINT32_MAX);
        std::printf("%s\n", what.c_str());
        // its value: cfl h / (Cs + |u|) = 0.2 x 0.015 m / (20 + |(0.3, -0.2, 0.1)|) m/s
        const std::string key = "(c + |u|), ";
        const std::size_t at = what.find(key);
        ASSERT_NE(at, std::string::npos);
        EXPECT_NEAR(std::stod(what.substr(at + key.size())), 0.2 * 0.015 / (20.0 + std::sqrt(0.14)), 1e-3 * 1.47e-4);
    }
}

// (33b), docs/model.md §9.5: under the leapfrog a wall particle's local sound speed holds the
// step only as far as it touches the fluid. A floor whose densities are stuck 14.5% above rho0
// (what the dynamic boundary leaves under a deposit, §9.5) under a layer of fluid at rest, with
// no gravity: touching the floor (its first layer dp above the floor's top layer, the lattice)
// the step is the wall's own, cfl h / (Cs 1.145^3); lifted so that its first layer is 1.8 h
// above the floor's top layer (still within the support 2h, where grad W is 1% of its peak) it is
// the fluid's, cfl h / Cs.
TEST(Leapfrog, AWallHoldsTheStepOnlyAsFarAsItTouchesTheFluid) {
    auto dt_with_fluid_at = [](double z0) {
        const std::string text = R"(
[domain]
min = [0.0, 0.0, -0.05]
max = [0.2, 0.2, 0.2]
periodic = ["x", "y"]
[physics]
gravity = [0.0, 0.0, 0.0]
[material]
rho0 = 1000.0
rheology = "newtonian"
mu = 0.01
[sound]
speed = 20.0
[numerics]
dp = 0.01
integrator = "leapfrog"
[[wall]]
name = "floor"
type = "box"
min = [0.0, 0.0, -0.04]
max = [0.2, 0.2, 0.0]
[[fluid]]
min = [0.0, 0.0, )" + std::to_string(z0) + R"(]
max = [0.2, 0.2, )" + std::to_string(z0 + 0.05) + R"(]
[output]
end_time = 0.1
)";
        CaseDefinition c = parse_case(text, "stuck_floor.toml");
        ParticleSet ps = build_particles(c);
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] != Kind::Fluid) ps.rho[i] = static_cast<Real>(1.145 * c.solver.rho0);
        Solver s(c.solver, ps, static_cast<int>(c.body_names().size()));
        s.step();
        return s.dt();
    };
    const double h = 1.73 * 0.01, cfl = 0.2, cs = 20.0;
    const double touching = dt_with_fluid_at(0.0), lifted = dt_with_fluid_at(1.8 * h - 0.01);
    std::printf("stuck floor (rho 1.145 rho0) under fluid at rest: dt %.4e s touching (wall's %.4e), %.4e s lifted to 1.8 h "
                "(fluid's %.4e)\n",
                touching, cfl * h / (cs * std::pow(1.145, 3)), lifted, cfl * h / cs);
    EXPECT_NEAR(touching, cfl * h / (cs * std::pow(1.145, 3)), 1e-3 * touching);
    EXPECT_NEAR(lifted, cfl * h / cs, 1e-3 * lifted);
}
