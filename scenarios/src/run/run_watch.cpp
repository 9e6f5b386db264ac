#include "debrisflow/scenarios/run_watch.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace debrisflow {

void RunWatch::after_step(double t, double ke, double max_speed, double dev) {
    max_density_deviation_ = std::max(max_density_deviation_, dev);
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
    if (max_density_deviation_ > kDensityDeviationWarning) {
        std::ostringstream s;
        s.precision(3);
        s << "the density of the debris deviated by up to " << 100 * max_density_deviation_
          << "% from rho0 (more than 3%): the flow was compressed; raise the sound speed ([sound] u_max or h_max)";
        w.push_back(s.str());
    }
    return w;
}

std::vector<double> RunWatch::save() const {
    return {max_speed_, max_density_deviation_, peak_ke_, rest_since_, last_t_};
}

void RunWatch::load(const std::vector<double>& v) {
    if (v.size() != 5) throw std::runtime_error("the checkpoint's run-watch state has " + std::to_string(v.size()) + " values, expected 5");
    max_speed_ = v[0];
    max_density_deviation_ = v[1];
    peak_ke_ = v[2];
    rest_since_ = v[3];
    last_t_ = v[4];
}

}  // namespace debrisflow
