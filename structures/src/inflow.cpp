#include <algorithm>

#include "debrisflow/structures/scene.hpp"

namespace debrisflow {

double Inflow::discharge_at(double t) const {
    if (hydrograph.empty() || t < hydrograph.front()[0] || t > hydrograph.back()[0]) return 0.0;
    for (std::size_t k = 1; k < hydrograph.size(); ++k)
        if (t <= hydrograph[k][0]) {
            const auto &a = hydrograph[k - 1], &b = hydrograph[k];
            const double f = (t - a[0]) / (b[0] - a[0]);
            return a[1] + f * (b[1] - a[1]);
        }
    return hydrograph.back()[1];
}

double Inflow::volume_until(double t) const {
    double v = 0;
    for (std::size_t k = 1; k < hydrograph.size(); ++k) {
        const auto &a = hydrograph[k - 1], &b = hydrograph[k];
        if (t <= a[0]) break;
        const double end = std::min(t, b[0]);
        v += 0.5 * (a[1] + discharge_at(end)) * (end - a[0]);  // trapezoid to min(t, b)
    }
    return v;
}

double Inflow::peak() const {
    double q = 0;
    for (const auto& p : hydrograph) q = std::max(q, p[1]);
    return q;
}

}  // namespace debrisflow
