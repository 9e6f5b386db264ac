// Case-file validation: every bad input names the file, the key and what is expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "debrisflow/scenarios/case_file.hpp"
#include "debrisflow/scenarios/memory_limit.hpp"
#include "test_support.hpp"

using namespace debrisflow;
namespace fs = std::filesystem;

namespace {

const std::string kGood = R"(
[domain]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.2, 0.5]
periodic = ["y"]
[material]
rho0 = 2650.0
rheology = "modified_hbp"
mu = 0.0
m = 100.0
phi_deg = 19.8
[numerics]
dp = 0.01
[[fluid]]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.1]
[[wall]]
name = "floor"
min = [0.0, 0.0, -0.04]
max = [1.0, 0.2, 0.0]
[output]
end_time = 1.0
)";

std::string error_of(const std::string& text) {
    try {
        parse_case(text, "bad.toml");
    } catch (const CaseError& e) {
        return e.what();
    }
    return "";
}

std::string edit(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

// kGood with walls under the floor's fluid and the strict viscous limit: a case that warns of
// nothing, the base of the warning tests.
std::string quiet_good() {
    return edit(edit(kGood, "min = [0.0, 0.0, 0.0]\nmax = [1.0, 0.2, 0.5]", "min = [0.0, 0.0, -0.05]\nmax = [1.0, 0.2, 0.5]"),
                "dp = 0.01", "dp = 0.01\nviscous_limit = \"apparent\"");
}

// The warnings build_particles() gives for a case text (named `name` in them).
std::vector<std::string> warnings_of(const std::string& text, const std::string& name) {
    std::vector<std::string> w;
    build_particles(parse_case(text, name), &w);
    return w;
}

}  // namespace

TEST(CaseFile, GoodCaseParsesWithUnitsConverted) {
    const CaseDefinition c = parse_case(kGood, "good.toml");
    EXPECT_NEAR(c.solver.rheology.phi, 19.8 * M_PI / 180.0, 1e-12);
    EXPECT_EQ(rheology_name(c.solver.rheology.law), "modified_hbp");
    EXPECT_NEAR(c.solver.sound_speed, 10.0 * std::sqrt(9.81 * 0.1), 1e-9);  // beta sqrt(g h_max)
    EXPECT_TRUE(c.solver.domain.periodic[1]);
    EXPECT_EQ(c.body_names().size(), 1u);
    EXPECT_EQ(c.solver.numerics.boundary, BoundaryModel::Dbc);  // the default
    EXPECT_EQ(parse_case(edit(kGood, "dp = 0.01", "dp = 0.01\nboundary = \"mdbc\""), "good.toml").solver.numerics.boundary,
              BoundaryModel::Mdbc);
    EXPECT_NEAR(c.solver.numerics.artificial_stress, 0.0, 1e-12);  // off unless asked for
    EXPECT_NEAR(parse_case(edit(kGood, "dp = 0.01", "dp = 0.01\nartificial_stress = 0.2"), "good.toml")
                    .solver.numerics.artificial_stress,
                0.2, 1e-12);
}

// A wall is as many layers as the support is spacings (rounded up): coef_h = 1.5 makes 3 at
// every dp, not 4 where 2 h / dp rounds to 3.0000000000000004 (dp = 0.003, 0.006, 0.011 m).
TEST(CaseFile, WallLayersDoNotDependOnTheRoundingOfDp) {
    for (const double dp : {0.003, 0.004, 0.006, 0.01, 0.011}) {
        const CaseDefinition c = test::load_sample("verification/dam_break.toml", dp);
        ASSERT_FALSE(c.walls.empty());
        for (const auto& w : c.walls) EXPECT_EQ(w.layers, 3) << w.name << " at dp = " << dp;
    }
}

// An output folder that holds one of the case's inputs is refused before anything is written
// (`--out .` in the inputs' folder overwrote a layer named like an output); a folder of its own
// beside them, or anywhere else, is not.
TEST(CaseFile, AnOutputFolderHoldingAnInputIsRefused) {
    const CaseDefinition c = test::load_sample("catchment/one_dam.toml");
    const std::string here = fs::path(test::sample("catchment/one_dam.toml")).parent_path().string();
    std::string m;
    try {
        check_out_dir_holds_no_input(c.input_files, here, "--out");
    } catch (const CaseError& e) {
        m = e.what();
    }
    EXPECT_NE(m.find("--out " + here + ": the folder holds the input "), std::string::npos) << m;
    EXPECT_THROW(check_out_dir_holds_no_input(c.input_files, here + "/.", "--out"), CaseError);
    EXPECT_THROW(check_out_dir_holds_no_input(c.input_files, here + "/..", "--out"), CaseError);  // a folder above the inputs
    EXPECT_NO_THROW(check_out_dir_holds_no_input(c.input_files, here + "/results", "--out"));
    EXPECT_NO_THROW(check_out_dir_holds_no_input(c.input_files, (fs::temp_directory_path() / "debrisflow_out_elsewhere").string(), "--out"));
    // every file the case names is an input: the DEM, the layers, the case itself
    for (const char* f : {"catchment.tif", "aoi.geojson", "release.geojson", "dams.geojson", "sections.geojson", "one_dam.toml"})
        EXPECT_TRUE(std::any_of(c.input_files.begin(), c.input_files.end(),
                                [&](const std::string& p) { return fs::path(p).filename() == f; }))
            << f;
}

TEST(CaseFile, ErrorsNameFileKeyAndExpectation) {
    struct Case {
        std::string from, to, expect;
    };
    const std::vector<Case> cases = {
        {"dp = 0.01", "dp = 0.01\ndtmin = 1e-6", "unknown key 'numerics.dtmin'"},
        {"phi_deg = 19.8", "phi_deg = 95.0", "key 'material.phi_deg': expected a number in [0, 89.999] [deg], got 95"},
        {"phi_deg = 19.8", "", "key 'material.phi_deg': expected a number"},
        {"phi_deg = 19.8", "phi_deg = 19.8\ntau_y = 5.0",
         "key 'material.tau_y': not a parameter of the modified_hbp law (it takes mu, n, m, phi_deg, c)"},
        {"rheology = \"modified_hbp\"", "rheology = \"modifed_hbp\"", "key 'material.rheology': expected one of \"newtonian\""},
        {"dp = 0.01", "dp = 0.01\nkernel = \"gauss\"", "key 'numerics.kernel': expected one of \"wendland\", \"cubic_spline\""},
        {"dp = 0.01", "dp = 0.01\nboundary = \"ghost\"", "key 'numerics.boundary': expected one of \"dbc\", \"mdbc\""},
        {"dp = 0.01", "dp = 0.01\nviscous_integration = \"semi\"",
         "key 'numerics.viscous_integration': expected one of \"explicit\", \"implicit\""},
        {"dp = 0.01", "dp = 0.01\nviscous_tolerance = 0.0", "key 'numerics.viscous_tolerance'"},
        {"dp = 0.01", "dp = 0.01\nwall_velocity = \"moving\"",
         "key 'numerics.wall_velocity': expected one of \"at_rest\", \"mirrored\""},
        {"dp = 0.01", "dp = 0.01\nwall_velocity = \"mirrored\"",
         "key 'numerics.wall_velocity': \"mirrored\" needs numerics.viscous_integration = \"implicit\""},
        {"dp = 0.01", "dp = 0.01\nviscous_max_iterations = 2.5", "key 'numerics.viscous_max_iterations': expected an integer"},
        {"dp = 0.01", "dp = 0.01\nartificial_stress = 2.0", "key 'numerics.artificial_stress': expected a number in [0, 1]"},
        // a support of one spacing holds no neighbour: the run would stand still
        {"dp = 0.01", "dp = 0.01\ncoef_h = 0.5", "key 'numerics.coef_h': expected a number in [1.2, 4], got 0.5"},
        {"rheology = \"modified_hbp\"", "rheology = \"hbp2\"", "key 'material.rheology': expected one of"},
        {"dp = 0.01", "dp = -0.01", "key 'numerics.dp': expected a number > 0 [m]"},
        {"dp = 0.01", "dp = 2.0", "key 'numerics.dp': expected dp smaller than the domain extent"},
        {"dp = 0.01", "dp = \"fine\"", "key 'numerics.dp': expected a number > 0 [m], got a string"},
        {"rho0 = 2650.0", "rho0 = 2.65", "key 'material.rho0'"},  // g/cm3 instead of kg/m3: out of range
        {"periodic = [\"y\"]", "periodic = [\"w\"]", "key 'domain.periodic'"},
        {"max = [1.0, 0.2, 0.5]", "max = [1.0, 0.05, 0.5]", "periodic axis y"},
        {"end_time = 1.0", "end_time = 0.0", "key 'output.end_time'"},
        {"[output]", "[outputs]", "unknown key 'outputs'"},
        {"min = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.1]", "min = [0.0, 0.0, 0.0]\nmax = [2.2, 0.2, 0.1]", "outside [domain]"},
        {"min = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.1]", "min = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2]",
         "key 'fluid.max': expected an array of 3 numbers [m]"},
        {"mu = 0.0", "mu = 0.0\nmu = 1.0", "malformed TOML"},
        {"[domain]\nmin = [0.0, 0.0, 0.0]\nmax = [1.0, 0.2, 0.5]\nperiodic = [\"y\"]", "",
         "missing table [terrain] (a terrain case: a DEM and a release) or [domain] (a box case"},
        {kGood, "", "the file holds no table: expected a case file (TOML) with [terrain]"},  // an empty file
        {"m = 100.0", "m = 0.0", "key 'material.m': expected a number in (0, 1e+09] [s], got 0"},  // no yield term at m = 0
        {"[output]", "[monitors]\ninterval = 2.0\n[output]",
         "key 'monitors.interval': expected a sampling interval no longer than the run (output.end_time = 1 s), got 2 s"},
        {"[output]", "[monitors]\nflow_path = [[0.5, 0.1], [0.5, 0.1]]\n[output]",
         "key 'monitors.flow_path': expected a path of some length (at least two distinct points), got one of length 0"},
    };
    for (const auto& c : cases) {
        const std::string msg = error_of(edit(kGood, c.from, c.to));
        EXPECT_NE(msg.find("bad.toml"), std::string::npos) << msg;
        EXPECT_NE(msg.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << msg;
    }
}

TEST(CaseFile, BinghamNeedsACap) {
    const std::string text = edit(kGood, "rheology = \"modified_hbp\"\nmu = 0.0\nm = 100.0\nphi_deg = 19.8",
                                  "rheology = \"bingham\"\nmu = 1.0\ntau_y = 20.0");
    EXPECT_NE(error_of(text).find("key 'material.mu_max'"), std::string::npos) << error_of(text);
}

TEST(CaseFile, FluidInsideWallsIsReportedAndNoFluidIsAnError) {
    // the fluid box 0.2 x 0.2 x 0.1 m at dp = 0.01 m: 4000 particles; a wall over its lower half
    // (z 0.00-0.05) comes first and keeps those sites: 2000 particles (0.002 m3) left out
    // (the stiff yield of kGood's m = 100 s is left out of the step's limit no more: it warns of
    // nothing else, see AYieldStressTooStiffForTheStep... below)
    const std::string good = edit(edit(kGood, "min = [0.0, 0.0, 0.0]\nmax = [1.0, 0.2, 0.5]", "min = [0.0, 0.0, -0.05]\nmax = [1.0, 0.2, 0.5]"),
                                  "dp = 0.01", "dp = 0.01\nviscous_limit = \"apparent\"");
    const std::string half = edit(good, "[[fluid]]", "[[wall]]\nname = \"block\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.2, 0.05]\n[[fluid]]");
    std::vector<std::string> warnings;
    const ParticleSet ps = build_particles(parse_case(half, "half.toml"), &warnings);
    EXPECT_EQ(ps.count(Kind::Fluid), 2000u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("2000 of its 4000 particles (0.002 m3"), std::string::npos) << warnings[0];
    // entirely inside: no fluid at all is an error naming the key
    const std::string inside = edit(half, "max = [0.2, 0.2, 0.05]", "max = [0.2, 0.2, 0.1]");
    try {
        build_particles(parse_case(inside, "inside.toml"));
        FAIL() << "no error";
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("key 'fluid'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("make no particle"), std::string::npos) << e.what();
    }
    // thinner than dp: the same error, and its warning
    const std::string thin = edit(good, "max = [0.2, 0.2, 0.1]", "max = [0.2, 0.2, 0.004]");
    EXPECT_THROW(build_particles(parse_case(thin, "thin.toml")), CaseError);
    // a clean case warns about nothing
    warnings.clear();
    build_particles(parse_case(good, "good.toml"), &warnings);
    EXPECT_TRUE(warnings.empty());
}

// Legal values that look like a unit mistake warn (case_file.hpp, unit_warnings()): a friction
// angle given in radians (0.35 rad = 20.05 deg), a cohesion given in kPa (4 kPa = 4000 Pa). The
// warning names the file, the key, the value and the unit the key takes; the intended values
// warn of nothing, nor do zero (no friction, no cohesion) and a law without the parameter.
TEST(CaseFile, AFrictionAngleInRadiansOrACohesionInKpaWarns) {
    const std::string good = quiet_good();
    const auto radians = warnings_of(edit(good, "phi_deg = 19.8", "phi_deg = 0.35"), "radians.toml");
    ASSERT_EQ(radians.size(), 1u);
    for (const char* part : {"radians.toml", "key 'material.phi_deg' = 0.35 deg", "looks like rad (0.35 rad = 20.0535 deg)", "takes deg"})
        EXPECT_NE(radians[0].find(part), std::string::npos) << part << " in: " << radians[0];
    const auto kpa = warnings_of(edit(good, "phi_deg = 19.8", "phi_deg = 19.8\nc = 4.0"), "kpa.toml");
    ASSERT_EQ(kpa.size(), 1u);
    for (const char* part : {"kpa.toml", "key 'material.c' = 4 Pa", "looks like kPa (4 kPa = 4000 Pa)", "takes Pa"})
        EXPECT_NE(kpa[0].find(part), std::string::npos) << part << " in: " << kpa[0];
    EXPECT_TRUE(warnings_of(good, "good.toml").empty());
    EXPECT_TRUE(warnings_of(edit(good, "phi_deg = 19.8", "phi_deg = 19.8\nc = 4000.0"), "pa.toml").empty());
    EXPECT_TRUE(warnings_of(edit(good, "phi_deg = 19.8", "phi_deg = 0.0"), "zero.toml").empty());
    // the original HBP takes a constant yield stress, no friction angle: nothing to warn about
    const std::string hbp = edit(edit(good, "rheology = \"modified_hbp\"", "rheology = \"hbp\""), "phi_deg = 19.8", "tau_y = 0.5");
    EXPECT_TRUE(warnings_of(hbp, "hbp.toml").empty());
}

// Over a bound, a value looks like a smaller unit (case_file.hpp, unit_warnings()): a [sound]
// u_max of 1200 m/s is 12 m/s in cm/s. What cannot take effect as planned warns too
// (plan_warnings()): a rest duration longer than the run that is to stop at rest, gravity
// pointing up in a box case. Each warning names the file and the key; the sample-like values
// (u_max 12 m/s, rest_duration 0.5 s of a 1 s run, gravity down) warn of nothing.
TEST(CaseFile, ASpeedInCmPerSecondAndWhatCannotTakeEffectWarn) {
    const std::string good = quiet_good();
    auto expect_one = [](const std::vector<std::string>& w, const std::vector<std::string>& parts) {
        ASSERT_EQ(w.size(), 1u);
        for (const std::string& part : parts) EXPECT_NE(w[0].find(part), std::string::npos) << part << " in: " << w[0];
    };
    const std::string sound = "[sound]\nu_max = 1200.0\n[output]";
    expect_one(warnings_of(edit(good, "[output]", sound), "cms.toml"),
               {"cms.toml", "key 'sound.u_max' = 1200 m/s", "over 100 m/s it looks like cm/s (1200 cm/s = 12 m/s)", "Cs = 12000 m/s"});
    EXPECT_TRUE(warnings_of(edit(good, "[output]", "[sound]\nu_max = 12.0\n[output]"), "ms.toml").empty());
    // snapshots or samples more often than the time step (kGood: dp 0.01 m, Cs = 10 sqrt(g 0.1 m)):
    // every step writes; 0.05 s does not warn
    expect_one(warnings_of(edit(good, "end_time = 1.0", "end_time = 1.0\ninterval = 1e-6"), "often.toml"),
               {"often.toml", "key 'output.interval': 1e-06 s is shorter than the time step", "writes a snapshot and its checkpoint"});
    expect_one(warnings_of(edit(good, "[output]", "[monitors]\ninterval = 1e-6\n[output]"), "sample.toml"),
               {"key 'monitors.interval': 1e-06 s is shorter than the time step", "every monitor samples"});
    EXPECT_TRUE(warnings_of(edit(good, "end_time = 1.0", "end_time = 1.0\ninterval = 0.05"), "seldom.toml").empty());
    const std::string rest = "end_time = 1.0\nstop_at_rest = true\nrest_duration = ";
    expect_one(warnings_of(edit(good, "end_time = 1.0", rest + "5.0"), "rest.toml"),
               {"rest.toml", "key 'output.rest_duration'", "5 s is longer than the run (output.end_time = 1 s)"});
    EXPECT_TRUE(warnings_of(edit(good, "end_time = 1.0", rest + "0.5"), "rest_ok.toml").empty());
    expect_one(warnings_of(edit(good, "[output]", "[physics]\ngravity = [0.0, 0.0, 9.81]\n[output]"), "up.toml"),
               {"up.toml", "key 'physics.gravity'", "points up"});
    EXPECT_TRUE(warnings_of(edit(good, "[output]", "[physics]\ngravity = [0.0, 0.0, -9.81]\n[output]"), "down.toml").empty());
    // kGood's column is 0.1 m deep: sqrt(g h) = 0.990 m/s, so Cs = 2 m/s is under 3 sqrt(g h) = 2.97 m/s, 3.5 m/s is not
    expect_one(warnings_of(edit(good, "[output]", "[sound]\nspeed = 2.0\n[output]"), "slow.toml"),
               {"slow.toml", "key 'sound': Cs = 2 m/s is under 3 sqrt(g h) = 2.971 m/s", "runs at Mach 0.4952"});
    EXPECT_TRUE(warnings_of(edit(good, "[output]", "[sound]\nspeed = 3.5\n[output]"), "fast.toml").empty());
}

// The yield stress at rest against the step (case_file.hpp, yield_stiffness()): kGood's column
// (0.1 m of rho0 = 2650, phi = 19.8 deg, c = 0, m = 100 s, mu = 0) has at its bed the yield
// tau_y = rho0 g H sin(phi) = 880.6 Pa, so mu_eff -> m tau_y = 8.8e4 Pa s at rest, whose explicit
// limit 0.125 h^2 rho0 / mu_eff (1.13e-6 s at h = 1.73 dp) is about 310x below the acoustic step
// cfl h / Cs (3.5e-4 s, Cs = 10 sqrt(g H)); the arithmetic here is independent of the code's.
TEST(CaseFile, AYieldStressTooStiffForTheStepIsNamedWithItsCost) {
    const CaseDefinition c = parse_case(kGood, "good.toml");
    const double H = 0.1, g = 9.81, rho0 = 2650.0, m = 100.0, phi = 19.8 * M_PI / 180.0, h = 1.73 * 0.01;
    const double mu_rest = m * rho0 * g * H * std::sin(phi);
    const double dt_yield = 0.125 * h * h * rho0 / mu_rest;
    const double dt_step = c.solver.numerics.cfl * h / (10.0 * std::sqrt(g * H));
    const auto y = yield_stiffness(c);
    ASSERT_TRUE(y.has_value());
    EXPECT_NEAR(y->depth_m, H, 1e-9);
    EXPECT_NEAR(y->mu_at_rest_pa_s, mu_rest, 1e-3 * mu_rest);
    EXPECT_NEAR(y->dt_yield_s, dt_yield, 1e-3 * dt_yield);
    EXPECT_NEAR(y->dt_step_s, dt_step, 1e-9 * dt_step);
    EXPECT_NEAR(y->ratio, dt_step / dt_yield, 1e-3 * dt_step / dt_yield);
    EXPECT_GT(y->ratio, 300.0);
    // the case's warnings name it, what it does and what it costs to resolve
    std::vector<std::string> warnings;
    build_particles(parse_case(edit(kGood, "min = [0.0, 0.0, 0.0]\nmax = [1.0, 0.2, 0.5]", "min = [0.0, 0.0, -0.05]\nmax = [1.0, 0.2, 0.5]"),
                               "good.toml"),
                    &warnings);  // (the domain reaching down to the floor's particles)
    ASSERT_EQ(warnings.size(), 1u);
    for (const char* part : {"yield stress at rest", "viscous_limit = \"apparent\"", "creeps faster", "x the steps",
                             "viscous_integration = \"implicit\""})
        EXPECT_NE(warnings[0].find(part), std::string::npos) << part << " in: " << warnings[0];
    // nothing where the step holds it: the strict limit, a weak regularisation (m = 0.1 s: the
    // ratio 0.31), a law without a yield stress
    EXPECT_FALSE(yield_stiffness(parse_case(edit(kGood, "dp = 0.01", "dp = 0.01\nviscous_limit = \"apparent\""), "a.toml")));
    EXPECT_FALSE(yield_stiffness(parse_case(edit(kGood, "dp = 0.01", "dp = 0.01\nviscous_integration = \"implicit\""), "i.toml")));
    EXPECT_FALSE(yield_stiffness(parse_case(edit(kGood, "m = 100.0", "m = 0.1"), "m.toml")));
    EXPECT_FALSE(yield_stiffness(parse_case(edit(kGood, "rheology = \"modified_hbp\"\nmu = 0.0\nm = 100.0\nphi_deg = 19.8",
                                                 "rheology = \"newtonian\"\nmu = 1000.0"), "n.toml")));
    // the depth under it grows the overburden and with it the ratio (as H / sqrt(H) = sqrt(H))
    const auto deeper = yield_stiffness(parse_case(edit(kGood, "max = [0.2, 0.2, 0.1]", "max = [0.2, 0.2, 0.4]"), "d.toml"));
    ASSERT_TRUE(deeper.has_value());
    EXPECT_NEAR(deeper->ratio / y->ratio, 2.0, 0.01);
}

TEST(CaseFile, MissingFileIsNamed) {
    try {
        load_case("/nonexistent/case.toml");
        FAIL();
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/case.toml: cannot open"), std::string::npos);
    }
    // a folder given as the case file: named as a folder, not as a case missing its tables
    const std::string folder = test::sample("torrent");
    try {
        load_case(folder);
        FAIL();
    } catch (const CaseError& e) {
        EXPECT_NE(std::string(e.what()).find(folder + ": is a folder; expected a case file"), std::string::npos) << e.what();
    }
}

TEST(CaseFile, BundledVerificationCasesParse) {
    for (const char* f : {"verification/dam_break.toml", "verification/hydrostatic_tank.toml",
                          "verification/poiseuille_newtonian.toml", "verification/poiseuille_bingham.toml"})
        EXPECT_NO_THROW(test::load_sample(f)) << f;
}

TEST(CaseFile, OverridesAreAppliedAndValidated) {
    const CaseDefinition c = parse_case(kGood, "good.toml", {"numerics.dp=0.015", "material.phi_deg=30"});
    EXPECT_DOUBLE_EQ(c.solver.dp, 0.015);
    EXPECT_NEAR(c.solver.rheology.phi, M_PI / 6, 1e-12);
    auto err = [&](const std::string& o) {
        try {
            parse_case(kGood, "good.toml", {o});
        } catch (const CaseError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(err("numerics.dp=-1").find("key 'numerics.dp'"), std::string::npos);
    EXPECT_NE(err("numerics.dpp=0.01").find("unknown key 'numerics.dpp'"), std::string::npos);
    // the error of an overridden key says where the value came from
    EXPECT_NE(err("numerics.dp=\"fine\"").find("got a string (the value comes from override 'numerics.dp=\"fine\"'"),
              std::string::npos) << err("numerics.dp=\"fine\"");
    EXPECT_NE(err("numerics.dpp=0.01").find("(the value comes from override 'numerics.dpp=0.01'"), std::string::npos);
    EXPECT_NE(err("dp=0.01").find("expected table.key=value"), std::string::npos);
    EXPECT_NE(err("nosuch.dp=0.01").find("no table [nosuch]"), std::string::npos);
    // a single table the file leaves out is made, and its keys are checked as in a file
    EXPECT_NEAR(parse_case(kGood, "good.toml", {"sound.u_max=15.0"}).solver.sound_speed, 150.0, 1e-9);
    EXPECT_NE(err("sound.u_maxx=15.0").find("unknown key 'sound.u_maxx'"), std::string::npos);
    // arrays of tables are not made
    EXPECT_NE(err("check_dam.name=\"Dam1\"").find("no table [check_dam]"), std::string::npos);
    // ... and where the file has them, the message says an override cannot address one (kGood's [[fluid]])
    EXPECT_NE(err("fluid.hydrostatic=false").find("[[fluid]] is an array of tables"), std::string::npos) << err("fluid.hydrostatic=false");
    EXPECT_NE(err("fluid[0].hydrostatic=false").find("[[fluid]] is an array of tables"), std::string::npos);
    // a binary file given as the case (a GeoTIFF): named as such, not as malformed TOML
    std::string binary = "II*";
    binary += std::string(1, '\0') + "\x08";
    const std::string b = [&] {
        try {
            parse_case(binary, "dem.tif");
        } catch (const CaseError& e) {
            return std::string(e.what());
        }
        return std::string();
    }();
    EXPECT_NE(b.find("dem.tif: not a text file: expected a case or matrix file"), std::string::npos) << b;
}

// The sound speed from the expected flow speed: Cs = beta u_max (beta 10 unless given), against
// the default beta sqrt(g h_max) (h_max = the 0.1 m fluid box: 10 sqrt(0.981) = 9.90 m/s); the
// rest rule's keys; contradictory keys are refused by name.
TEST(CaseFile, SoundSpeedFromTheFlowSpeedAndTheRestRule) {
    EXPECT_NEAR(parse_case(kGood, "good.toml").solver.sound_speed, 10.0 * std::sqrt(9.81 * 0.1), 1e-9);
    EXPECT_NEAR(parse_case(kGood + "[sound]\nu_max = 15.0\n", "good.toml").solver.sound_speed, 150.0, 1e-9);
    EXPECT_NEAR(parse_case(kGood + "[sound]\nu_max = 5.0\nbeta = 20.0\n", "good.toml").solver.sound_speed, 100.0, 1e-9);
    EXPECT_NE(error_of(kGood + "[sound]\nspeed = 50.0\nu_max = 5.0\n").find("key 'sound.u_max'"), std::string::npos);
    EXPECT_NE(error_of(kGood + "[sound]\nh_max = 1.0\nu_max = 5.0\n").find("key 'sound.u_max'"), std::string::npos);
    const std::string with_rest = R"(
[output]
end_time = 1.0
stop_at_rest = true
rest_ke_fraction = 0.0
rest_speed = 0.01
rest_duration = 0.5
)";
    std::string text = kGood.substr(0, kGood.find("[output]")) + with_rest;
    const RestRule r = parse_case(text, "good.toml").output.rest;
    EXPECT_TRUE(r.stop);
    EXPECT_EQ(r.ke_fraction, 0.0);
    EXPECT_NEAR(r.speed, 0.01, 1e-12);
    EXPECT_NEAR(r.duration_s, 0.5, 1e-12);
    text.replace(text.find("rest_speed = 0.01"), 17, "rest_speed = 0.0");
    EXPECT_NE(error_of(text).find("key 'output.rest_ke_fraction'"), std::string::npos) << error_of(text);
}

// The memory a case needs is estimated before any particle is built: a case above the limit is
// refused at once (not std::bad_alloc after tens of seconds), naming dp, the estimate and the
// dp that fits; the dp suggested does fit. The good case (0.2 x 0.2 x 0.1 m of fluid at 1 cm:
// 4000 particles, 1 x 0.2 x 0.04 m of floor: 8000) needs about 2.6 MiB.
TEST(CaseFile, ACaseAboveTheMemoryLimitIsRefusedBeforeAllocation) {
    auto refused = [](const std::string& text, double limit) {
        try {
            parse_case(text, "big.toml", {}, nullptr, limit);
        } catch (const CaseError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(refused(kGood, 16 << 20), "");
    EXPECT_NE(refused(kGood, 1 << 20), "");
    // 1e-5 m: 4e11 fluid particles; an explicit 1 GiB limit
    const std::string tiny = edit(kGood, "dp = 0.01", "dp = 1e-5");
    const std::string e = refused(tiny, 1024.0 * 1024 * 1024);
    EXPECT_NE(e.find("big.toml: key 'numerics.dp': at dp = 1e-05 m"), std::string::npos) << e;
    EXPECT_NE(e.find("above the limit of 1 GiB"), std::string::npos) << e;
    EXPECT_NE(e.find("more particles than the 4.29e+09 the engine indexes"), std::string::npos) << e;
    // the dp it names fits the limit, and 1% less does not
    const auto at = e.find("Expected dp >= ");
    ASSERT_NE(at, std::string::npos) << e;
    const double dp_fit = std::stod(e.substr(at + 15));
    const auto sites = [&](double l) { return std::floor(l / dp_fit + 1e-6); };
    const ParticleCounts n{sites(0.2) * sites(0.2) * sites(0.1), sites(1.0) * sites(0.2) * sites(0.04)};
    EXPECT_LE(estimate_memory(n).setup_peak_bytes, 1024.0 * 1024 * 1024);
    EXPECT_EQ(refused(edit(kGood, "dp = 0.01", "dp = " + std::to_string(dp_fit * 1.01)), 1024.0 * 1024 * 1024), "");
    EXPECT_NE(refused(edit(kGood, "dp = 0.01", "dp = " + std::to_string(dp_fit * 0.97)), 1024.0 * 1024 * 1024), "");
    // the default limit is the memory available
    EXPECT_GT(memory_available_bytes(), 0.0);
    EXPECT_NE(refused(tiny, 0), "");
    // sizes on the command line
    EXPECT_DOUBLE_EQ(parse_memory_size("8G", "--max-memory"), 8.0 * 1024 * 1024 * 1024);
    EXPECT_DOUBLE_EQ(parse_memory_size("512MiB", "--max-memory"), 512.0 * 1024 * 1024);
    EXPECT_DOUBLE_EQ(parse_memory_size("1e6", "--max-memory"), 1e6);
    EXPECT_THROW(parse_memory_size("8X", "--max-memory"), std::invalid_argument);
    EXPECT_THROW(parse_memory_size("-1G", "--max-memory"), std::invalid_argument);
}

// What a message says is wrong: an array's content and length, the element that is not a
// number; the known keys of a table are all of them, not only those read before the bad one.
TEST(CaseFile, MessagesShowTheBadValueAndEveryKnownKey) {
    std::string e = error_of(edit(kGood, "min = [0.0, 0.0, 0.0]\nmax = [1.0, 0.2, 0.5]", "min = [0.0, 0.0]\nmax = [1.0, 0.2, 0.5]"));
    EXPECT_NE(e.find("key 'domain.min': expected an array of 3 numbers [m], got [ 0.0, 0.0 ] (2 elements)"), std::string::npos) << e;
    e = error_of(edit(kGood, "min = [0.0, 0.0, 0.0]\nmax = [1.0, 0.2, 0.5]", "min = [0.0, \"a\", 0.0]\nmax = [1.0, 0.2, 0.5]"));
    EXPECT_NE(e.find("element 2 is a string"), std::string::npos) << e;
    // [sound] with speed: beta, h_max and u_max are known keys too
    e = error_of(kGood + "[sound]\nspeed = 20.0\nspede = 1\n");
    EXPECT_NE(e.find("unknown key 'sound.spede' (known keys here: beta, h_max, speed, u_max)"), std::string::npos) << e;
}
