#include "debrisflow/reporting/design_loads.hpp"

#include <algorithm>

#include <cmath>

namespace debrisflow {

std::vector<FormulaLoad> design_formulas(const ApproachFlow& f, double rho, const LoadSpec& s) {
    constexpr double g = 9.81;
    const double h = std::max(0.0, f.depth_m), v = std::abs(f.velocity_ms), w = std::max(0.0, f.width_m);
    const double face = h * w;
    std::vector<FormulaLoad> out;
    const double p_dyn = s.hydrodynamic_a * rho * v * v;
    out.push_back({"hydrodynamic", p_dyn, p_dyn * face});
    const double p_st = s.hydrostatic_k * rho * g * h;
    out.push_back({"hydrostatic", p_st, 0.5 * p_st * face});
    const double p_hh = 5.0 * rho * std::pow(v, 0.8) * std::pow(g * h, 0.6);
    out.push_back({"hubl_holzinger_2003", p_hh, p_hh * face});
    const double F_kwan = s.kwan_alpha * rho * v * v * face + 0.5 * s.kwan_k * rho * g * h * face;
    out.push_back({"kwan_2012", face > 0 ? F_kwan / face : 0.0, F_kwan});
    return out;
}

std::vector<double> moving_average(const std::vector<double>& t, const std::vector<double>& v, double window) {
    if (window <= 0 || t.size() != v.size() || t.size() < 2) return v;
    // the series as the straight lines between its samples, integrated over [t_i - w/2, t_i + w/2]
    // within the series and divided by that length: the mean of the signal over the window,
    // whatever the sample times (with samples 0.5 s apart and a step's jitter of a few ms, a
    // count of the samples in the window took 2 or 3 of them, lopsidedly)
    std::vector<double> cum(t.size(), 0.0);  // the integral from t[0] to t[k]
    for (std::size_t k = 1; k < t.size(); ++k) cum[k] = cum[k - 1] + 0.5 * (v[k] + v[k - 1]) * (t[k] - t[k - 1]);
    const auto integral_to = [&](double x) {  // from t[0] to x, x within [t[0], t.back()]
        const std::size_t k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
        if (k == 0) return 0.0;
        if (k >= t.size()) return cum.back();
        const double f = (x - t[k - 1]) / (t[k] - t[k - 1]);
        const double vx = v[k - 1] + f * (v[k] - v[k - 1]);
        return cum[k - 1] + 0.5 * (v[k - 1] + vx) * (x - t[k - 1]);
    };
    std::vector<double> out(v.size(), 0.0);
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double a = std::max(t.front(), t[i] - 0.5 * window), b = std::min(t.back(), t[i] + 0.5 * window);
        out[i] = b > a ? (integral_to(b) - integral_to(a)) / (b - a) : v[i];
    }
    return out;
}

SeriesPeak filtered_peak(const std::vector<double>& t, const std::vector<double>& v, double window) {
    const std::vector<double> f = moving_average(t, v, window);
    // a window fits when it reaches no further than half a sample spacing beyond the series
    const double spacing = t.size() > 1 ? (t.back() - t.front()) / static_cast<double>(t.size() - 1) : 0.0;
    const double half = window > 0 ? std::max(0.0, 0.5 * window - 0.5 * spacing) : 0.0;
    const bool fits = !t.empty() && t.back() - t.front() >= 2 * half;
    // the run ended within half a window of the series' largest value (an impact it cut short):
    // the samples there count too, over the part of their window that fits
    std::size_t largest = 0;
    for (std::size_t r = 0; r < v.size(); ++r)
        if (v[r] > v[largest]) largest = r;
    const bool cut = fits && !v.empty() && v[largest] > 0 && t[largest] > t.back() - half + 1e-12;
    SeriesPeak p;
    bool any = false;
    for (std::size_t r = 0; r < f.size(); ++r) {
        if (fits && (t[r] < t.front() + half - 1e-12 || (!cut && t[r] > t.back() - half + 1e-12))) continue;
        if (!any || f[r] > p.value) p = {f[r], t[r]};
        any = true;
    }
    p.cut_by_end = cut;
    return p;
}

}  // namespace debrisflow
