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
        w.after_step(t, ke(t), 1.0, 0.0);
        if (t < 6.0 - 1e-9) EXPECT_FALSE(w.at_rest()) << t;  // the bump at 4 s restarts the 2 s
    }
    EXPECT_TRUE(w.at_rest());
    EXPECT_TRUE(w.should_stop());
    EXPECT_NEAR(w.rest_since(), 4.02, 1e-9);
    RestRule keep_going = rule;
    keep_going.stop = false;
    RunWatch v(keep_going, 50.0);
    v.after_step(1.0, 100.0, 1.0, 0.0);
    v.after_step(4.0, 0.1, 1.0, 0.0);
    v.after_step(6.5, 0.1, 1.0, 0.0);
    EXPECT_TRUE(v.at_rest());
    EXPECT_FALSE(v.should_stop());
}

TEST(RunWatch, RestBySpeedAndTheCompressibilityWarnings) {
    RestRule rule;
    rule.ke_fraction = 0.0;
    rule.speed = 0.01;
    rule.duration_s = 1.0;
    RunWatch w(rule, 40.0);
    w.after_step(0.5, 10.0, 12.0, 0.02);   // Mach 0.3 exactly: no warning yet
    EXPECT_NEAR(w.max_mach(), 0.3, 1e-12);
    EXPECT_TRUE(w.warnings().empty());
    w.after_step(1.0, 1.0, 0.005, 0.035);  // slower than 0.01 m/s from here; 3.5% density deviation
    w.after_step(2.0, 1.0, 0.005, 0.01);
    EXPECT_TRUE(w.at_rest());
    EXPECT_NEAR(w.max_density_deviation(), 0.035, 1e-12);
    ASSERT_EQ(w.warnings().size(), 1u);
    EXPECT_NE(w.warnings()[0].find("3.5%"), std::string::npos) << w.warnings()[0];
    w.after_step(2.5, 1.0, 14.0, 0.0);     // Mach 0.35: a warning; moving again: no longer at rest
    EXPECT_FALSE(w.at_rest());
    ASSERT_EQ(w.warnings().size(), 2u);
    EXPECT_NE(w.warnings()[0].find("Mach number was 0.35"), std::string::npos) << w.warnings()[0];
}

TEST(RunWatch, StateRoundTripsThroughACheckpoint) {
    RestRule rule;
    RunWatch a(rule, 50.0), b(rule, 50.0);
    a.after_step(1.0, 100.0, 20.0, 0.04);
    a.after_step(2.0, 0.5, 0.1, 0.01);
    b.load(a.save());
    EXPECT_EQ(b.save(), a.save());
    EXPECT_EQ(b.rest_since(), a.rest_since());
    EXPECT_EQ(b.max_mach(), a.max_mach());
    a.after_step(4.5, 0.5, 0.1, 0.0);
    b.after_step(4.5, 0.5, 0.1, 0.0);
    EXPECT_TRUE(a.at_rest());
    EXPECT_TRUE(b.at_rest());
    EXPECT_THROW(b.load({1.0, 2.0}), std::runtime_error);
}
