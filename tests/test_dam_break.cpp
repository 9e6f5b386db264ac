// 3D dam break: surge front against Martin & Moyce (1952) and Koshizuka & Oka (1996), T <= 3
// (Z = x_front / a, T = t sqrt(2 g / a)): the RMS relative error against each data set within 10%.
// Pointwise the SPH front (frictionless bed, instant gate) runs up to ~13% ahead of the slowest
// Koshizuka & Oka points; the two experiments differ from each other by ~8% at T = 2.7.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "test_support.hpp"

using namespace debrisflow;

namespace {

struct Point {
    double T, Z;
};

std::vector<Point> read_reference(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << path;
    std::vector<Point> pts;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
        std::istringstream s(line);
        Point p;
        char comma;
        s >> p.T >> comma >> p.Z;
        pts.push_back(p);
    }
    return pts;
}

double front(const Solver& s) {
    const auto& ps = s.particles();
    double xmax = 0.0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) xmax = std::max(xmax, double(ps.x[i]));
    return xmax + 0.5 * s.config().dp;
}

}  // namespace

TEST(DamBreak, SurgeFrontMatchesExperimentsUpToT3) {
    for (const Integrator integrator : test::kIntegrators) {  // the figures under both integrators
        SCOPED_TRACE(test::name(integrator));
        const double a = 0.1, g = 9.81;
        CaseDefinition c = test::load_sample("verification/dam_break.toml", a / 10.0);
        c.solver.numerics.integrator = integrator;
        auto s = test::make_solver(c);
        const double t_of_T = 1.0 / std::sqrt(2.0 * g / a);
        struct Set {
            const char* file;
            std::vector<Point> pts;
            double sum2 = 0.0;
        };
        std::vector<Set> sets{{"verification/reference/dam_break_martin_moyce_1952.csv", {}},
                              {"verification/reference/dam_break_koshizuka_oka_1996.csv", {}}};
        std::vector<std::pair<Point, std::size_t>> all;
        for (std::size_t k = 0; k < sets.size(); ++k)
            for (const auto& p : read_reference(test::sample(sets[k].file)))
                if (p.T > 0.0 && p.T <= 3.0) {
                    sets[k].pts.push_back(p);
                    all.emplace_back(p, k);
                }
        ASSERT_GE(sets[0].pts.size(), 4u);
        ASSERT_GE(sets[1].pts.size(), 4u);
        std::sort(all.begin(), all.end(), [](const auto& l, const auto& r) { return l.first.T < r.first.T; });
        for (const auto& [p, k] : all) {
            // front at time T: linear interpolation between the steps around it
            double x_prev = front(*s), t_prev = s->time();
            while (s->time() < p.T * t_of_T) {
                x_prev = front(*s);
                t_prev = s->time();
                s->step();
            }
            const double w = (p.T * t_of_T - t_prev) / (s->time() - t_prev);
            const double Z = ((1 - w) * x_prev + w * front(*s)) / a;
            const double err = (Z - p.Z) / p.Z;
            sets[k].sum2 += err * err;
            std::printf("%s T = %.3f  Z_sph = %.3f  Z_exp = %.3f  error = %+.1f%%\n", k == 0 ? "M&M" : "K&O", p.T, Z, p.Z,
                        100 * err);
        }
        for (const auto& set : sets) {
            const double rms = std::sqrt(set.sum2 / set.pts.size());
            std::printf("%s (%s): RMS front error for T <= 3 = %.1f%% over %zu points\n", set.file, test::name(integrator).c_str(), 100 * rms, set.pts.size());
            EXPECT_LT(rms, 0.10) << set.file;
        }
    }
}
