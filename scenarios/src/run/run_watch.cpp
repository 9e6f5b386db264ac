#include "debrisflow/scenarios/run_watch.hpp"

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace debrisflow {

void RunWatch::after_step(double t, double ke, double max_speed, const DensityDeviation& dev) {
    if (dev.largest > worst_.largest) {
        worst_ = dev;
        worst_t_ = t;
    }
    max_p99_ = std::max(max_p99_, dev.p99);
    max_speed_ = std::max(max_speed_, max_speed);
    peak_ke_ = std::max(peak_ke_, ke);
    const bool quiet = (rule_.ke_fraction > 0 && ke <= rule_.ke_fraction * peak_ke_) ||
                       (rule_.speed > 0 && max_speed < rule_.speed);
    if (!quiet) rest_since_ = -1;
    else if (rest_since_ < 0) rest_since_ = t;
    last_t_ = t;
}

std::vector<std::string> RunWatch::warnings() const {
    std::vector<std::string> w;
    if (max_mach() > kMachWarning) {
        std::ostringstream s;
        s.precision(3);
        s << "the largest Mach number was " << max_mach() << " (|u|max " << max_speed_ << " m/s against Cs = " << cs_
          << " m/s): weakly compressible SPH assumes Mach <= 0.1 (density errors go as Mach^2), so pressures, loads "
             "and speeds are not to be trusted; raise the sound speed ([sound] u_max, Cs = 10 u_max)";
        w.push_back(s.str());
    }
    if (worst_.largest > kDensityDeviationWarning) {
        std::ostringstream s;
        s.precision(3);
        s << "the density of the debris deviated by up to " << 100 * worst_.largest << "% from rho0 (more than 3%)";
        if (worst_t_ <= 0) {  // resumed from a checkpoint of before 2026-12-24, which kept the largest only
            s << ": raise the sound speed ([sound] u_max or h_max)";
            w.push_back(s.str());
            return w;
        }
        s << ", " << (worst_.at_largest > 0 ? "compressed" : "expanded (in tension)") << ", at t = " << std::fixed
          << std::setprecision(1) << worst_t_ << " s at (" << worst_.where[0] << ", " << worst_.where[1] << ", " << worst_.where[2]
          << "); 99% of the debris stayed within " << std::defaultfloat << std::setprecision(2) << 100 * max_p99_
          << "% at every step";
        if (p99_since_ > 0) s << " from t = " << std::fixed << std::setprecision(1) << p99_since_ << " s (the resume)";
        if (max_p99_ > kDensityDeviationWarning)
            s << ": the bulk of the flow was compressed or stretched; raise the sound speed ([sound] u_max or h_max)";
        else if (worst_.at_largest > 0)
            s << ": the excess is local, an impact; where it is at a structure whose load you use, raise the sound "
                 "speed ([sound] u_max or h_max)";
        else
            s << ": the excess is local and no compression: particles stretched apart (in tension), as at the thin edge "
                 "of a flow or a deposit, where the pressures are not the flow's";
        w.push_back(s.str());
    }
    return w;
}

std::vector<double> RunWatch::save() const {
    return {max_speed_, worst_.largest, peak_ke_, rest_since_, last_t_, worst_.at_largest,
            worst_.where[0], worst_.where[1], worst_.where[2], worst_t_, max_p99_, p99_since_};
}

void RunWatch::load(const std::vector<double>& v) {
    // 5 values: a checkpoint written before the deviation's place and percentile were kept; 11:
    // before the percentile's start was (a run resumed from a 5-value checkpoint counts it from there)
    if (v.size() != 5 && v.size() != 11 && v.size() != 12)
        throw std::runtime_error("the checkpoint's run-watch state has " + std::to_string(v.size()) +
                                 " values, expected 12 (or 11, 5)");
    max_speed_ = v[0];
    worst_ = DensityDeviation{};
    worst_.largest = v[1];
    peak_ke_ = v[2];
    rest_since_ = v[3];
    last_t_ = v[4];
    worst_t_ = max_p99_ = 0;
    if (v.size() >= 11) {
        worst_.at_largest = v[5];
        worst_.where = {v[6], v[7], v[8]};
        worst_t_ = v[9];
        max_p99_ = v[10];
    }
    // the percentile counts from the start, or from a resume of a checkpoint that did not keep it
    p99_since_ = v.size() == 12 ? v[11] : v.size() == 5 ? last_t_ : 0.0;
}

}  // namespace debrisflow
