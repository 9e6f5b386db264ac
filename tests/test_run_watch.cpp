// The run watch (scenarios/run_watch.hpp): when the debris counts as at rest, the largest Mach
// number and density deviation, the warnings above 0.3 and 3%, and its state in checkpoints;
// against series whose answers are known by construction.
#include <gtest/gtest.h>

#include <stdexcept>

#include "debrisflow/scenarios/run_watch.hpp"

using namespace debrisflow;

TEST(RunWatch, RestNeedsTheKineticEnergyBelowItsFractionForTheWholeDuration) {
    RestRule rule;
    rule.stop = true;  // ke_fraction 0.01, duration 2 s
    RunWatch w(rule, 50.0);
    // peak 100 J at t = 1 s; 0.5 J (0.5% of the peak) from t = 3 s, one bump to 2 J at t = 4 s
    auto ke = [](double t) { return t < 1.0 ? 100.0 * t : t < 3.0 ? 100.0 : (t > 3.99 && t < 4.01) ? 2.0 : 0.5; };
    for (int k = 1; k <= 310; ++k) {
        const double t = 0.02 * k;
        w.after_step(t, ke(t), 1.0, {0.0});
        if (t < 6.0 - 1e-9) EXPECT_FALSE(w.at_rest()) << t;  // the bump at 4 s restarts the 2 s
    }
    EXPECT_TRUE(w.at_rest());
    EXPECT_TRUE(w.should_stop());
    EXPECT_NEAR(w.rest_since(), 4.02, 1e-9);
    RestRule keep_going = rule;
    keep_going.stop = false;
    RunWatch v(keep_going, 50.0);
    v.after_step(1.0, 100.0, 1.0, {0.0});
    v.after_step(4.0, 0.1, 1.0, {0.0});
    v.after_step(6.5, 0.1, 1.0, {0.0});
    EXPECT_TRUE(v.at_rest());
    EXPECT_FALSE(v.should_stop());
}

TEST(RunWatch, RestBySpeedAndTheCompressibilityWarnings) {
    RestRule rule;
    rule.ke_fraction = 0.0;
    rule.speed = 0.01;
    rule.duration_s = 1.0;
    RunWatch w(rule, 40.0);
    w.after_step(0.5, 10.0, 12.0, {0.02});   // Mach 0.3 exactly: no warning yet
    EXPECT_NEAR(w.max_mach(), 0.3, 1e-12);
    EXPECT_TRUE(w.warnings().empty());
    w.after_step(1.0, 1.0, 0.005, {0.035});  // slower than 0.01 m/s from here; 3.5% density deviation
    w.after_step(2.0, 1.0, 0.005, {0.01});
    EXPECT_TRUE(w.at_rest());
    EXPECT_NEAR(w.max_density_deviation(), 0.035, 1e-12);
    ASSERT_EQ(w.warnings().size(), 1u);
    EXPECT_NE(w.warnings()[0].find("3.5%"), std::string::npos) << w.warnings()[0];
    w.after_step(2.5, 1.0, 14.0, {0.0});     // Mach 0.35: a warning; moving again: no longer at rest
    EXPECT_FALSE(w.at_rest());
    ASSERT_EQ(w.warnings().size(), 2u);
    EXPECT_NE(w.warnings()[0].find("Mach number was 0.35"), std::string::npos) << w.warnings()[0];
}

// The warning says how the largest deviation arose (its sign, when and where) and whether the
// bulk (each step's 99th percentile) went past 3% too.
TEST(RunWatch, TheDensityWarningNamesTheSignThePlaceAndTheBulk) {
    RunWatch local(RestRule{}, 100.0), bulk(RestRule{}, 100.0);
    DensityDeviation impact{0.048, 0.048, {600064.2, 5100060.8, 1031.7}, 0.004};
    DensityDeviation tail{0.231, -0.231, {600165.3, 5100060.1, 1012.2}, 0.0038};
    local.after_step(2.5, 1e6, 16.7, impact);
    local.after_step(44.8, 1e3, 2.4, tail);
    local.after_step(45.0, 1e3, 2.4, DensityDeviation{0.2, -0.2, {0, 0, 0}, 0.009});  // smaller: not the largest
    EXPECT_NEAR(local.max_density_deviation(), 0.231, 1e-12);
    EXPECT_NEAR(local.largest_density_deviation().at_largest, -0.231, 1e-12);
    EXPECT_NEAR(local.largest_density_deviation_time(), 44.8, 1e-12);
    EXPECT_NEAR(local.max_density_deviation_p99(), 0.009, 1e-12);  // the largest percentile of any step
    ASSERT_EQ(local.warnings().size(), 1u);
    const std::string w = local.warnings()[0];
    for (const char* part : {"23.1%", "expanded (in tension)", "t = 44.8 s", "(600165.3, 5100060.1, 1012.2)", "within 0.9%",
                             "local and no compression"})
        EXPECT_NE(w.find(part), std::string::npos) << part << " in: " << w;
    RunWatch hit(RestRule{}, 100.0);
    hit.after_step(2.5, 1e6, 16.7, impact);
    ASSERT_EQ(hit.warnings().size(), 1u);
    for (const char* part : {"4.8%", "compressed", "t = 2.5 s", "local, an impact", "raise the sound speed"})
        EXPECT_NE(hit.warnings()[0].find(part), std::string::npos) << part << " in: " << hit.warnings()[0];
    bulk.after_step(3.0, 1e6, 16.7, DensityDeviation{0.12, 0.12, {1, 2, 3}, 0.05});
    ASSERT_EQ(bulk.warnings().size(), 1u);
    for (const char* part : {"12%", "compressed", "within 5%", "the bulk of the flow"})
        EXPECT_NE(bulk.warnings()[0].find(part), std::string::npos) << part << " in: " << bulk.warnings()[0];
}

TEST(RunWatch, StateRoundTripsThroughACheckpoint) {
    RestRule rule;
    RunWatch a(rule, 50.0), b(rule, 50.0);
    a.after_step(1.0, 100.0, 20.0, {0.04});
    a.after_step(2.0, 0.5, 0.1, {0.01});
    b.load(a.save());
    EXPECT_EQ(b.save(), a.save());
    EXPECT_EQ(b.rest_since(), a.rest_since());
    EXPECT_EQ(b.max_mach(), a.max_mach());
    a.after_step(4.5, 0.5, 0.1, {0.0});
    b.after_step(4.5, 0.5, 0.1, {0.0});
    EXPECT_TRUE(a.at_rest());
    EXPECT_TRUE(b.at_rest());
    EXPECT_THROW(b.load({1.0, 2.0}), std::runtime_error);
    // the deviation's place and percentile come back too
    RunWatch e(rule, 50.0), f(rule, 50.0);
    e.after_step(1.0, 100.0, 20.0, DensityDeviation{0.06, -0.06, {10.0, 20.0, 30.0}, 0.01});
    f.load(e.save());
    EXPECT_EQ(f.save(), e.save());
    EXPECT_EQ(f.largest_density_deviation().where[1], 20.0);
    EXPECT_EQ(f.max_density_deviation_p99(), 0.01);
    // a checkpoint of the earlier five values still loads: the largest without its place
    RunWatch old(rule, 50.0);
    old.load({20.0, 0.04, 100.0, -1.0, 2.0});
    EXPECT_EQ(old.max_density_deviation(), 0.04);
    EXPECT_EQ(old.max_density_deviation_p99(), 0.0);
    ASSERT_EQ(old.warnings().size(), 2u);  // Mach 0.4, and the largest deviation, 4%, without a place it does not know
    EXPECT_NE(old.warnings()[1].find("deviated by up to 4%"), std::string::npos) << old.warnings()[1];
    EXPECT_EQ(old.warnings()[1].find(" at ("), std::string::npos) << old.warnings()[1];
    // its percentile counts from the resume (t = 2 s, its last step), and a later checkpoint keeps that
    EXPECT_DOUBLE_EQ(old.density_deviation_p99_since(), 2.0);
    EXPECT_DOUBLE_EQ(f.density_deviation_p99_since(), 0.0);
    old.after_step(2.5, 100.0, 20.0, DensityDeviation{0.05, 0.05, {1.0, 2.0, 3.0}, 0.01});
    RunWatch again(rule, 50.0);
    again.load(old.save());
    EXPECT_DOUBLE_EQ(again.density_deviation_p99_since(), 2.0);
    ASSERT_EQ(again.warnings().size(), 2u);
    EXPECT_NE(again.warnings()[1].find("within 1% at every step from t = 2.0 s (the resume)"), std::string::npos)
        << again.warnings()[1];
    // the eleven values of a checkpoint of 2026-12-24 count it from the start
    std::vector<double> eleven = e.save();
    eleven.pop_back();
    RunWatch g(rule, 50.0);
    g.load(eleven);
    EXPECT_DOUBLE_EQ(g.density_deviation_p99_since(), 0.0);
    EXPECT_DOUBLE_EQ(g.max_density_deviation_p99(), 0.01);
}
