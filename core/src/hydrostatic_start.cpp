#include "debrisflow/core/hydrostatic_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "debrisflow/core/equation_of_state_tait.hpp"

namespace debrisflow {

int free_surface_axis(const std::array<double, 3>& gravity, const std::array<bool, 3>& periodic) {
    int axis = -1;
    double largest = 0.0;
    for (int a = 0; a < 3; ++a)
        if (!periodic[a] && std::abs(gravity[a]) > largest) { largest = std::abs(gravity[a]); axis = a; }
    return axis;
}

namespace {

// The fluid of one column of lattice points along the free-surface normal: heights sorted upwards.
struct Column {
    std::vector<double> heights;
    double bottom() const { return heights.front(); }
    // Fluid depth above height y: each particle stands for dp of fluid centred on its height.
    double overburden(double y, double dp) const {
        const double half = 0.5 * dp, eps = 1e-6 * dp;
        const auto above = heights.end() - std::upper_bound(heights.begin(), heights.end(), y + half - eps);
        double d = dp * static_cast<double>(above);
        // a particle whose slice [h - dp/2, h + dp/2] contains y adds the part above y
        const auto first = std::lower_bound(heights.begin(), heights.end(), y - half + eps);
        for (auto it = first; it != heights.end() && *it <= y + half - eps; ++it) d += *it + half - y;
        return d;
    }
};

}  // namespace

void set_hydrostatic_start(ParticleSet& ps, const std::vector<char>& hydrostatic, const HydrostaticStart& s) {
    const int n = free_surface_axis(s.gravity, s.domain.periodic);
    if (n < 0 || s.dp <= 0.0) return;
    const int a1 = (n + 1) % 3, a2 = (n + 2) % 3;
    const double up = s.gravity[n] < 0 ? 1.0 : -1.0, gn = std::abs(s.gravity[n]), dp = s.dp;
    auto coord = [&](std::size_t i, int a) { return a == 0 ? double(ps.x[i]) : a == 1 ? double(ps.y[i]) : double(ps.z[i]); };
    auto height = [&](std::size_t i) { return up * coord(i, n); };
    // Lattice index of a lateral coordinate; periodic axes wrap, so the columns either side of
    // the wrap are neighbours.
    auto lattice = [&](double x, int a) {
        long long k = static_cast<long long>(std::floor(x / dp));
        if (s.domain.periodic[a]) {
            const long long k0 = std::llround(s.domain.lo[a] / dp), nk = std::max(1LL, std::llround(s.domain.length(a) / dp));
            k = ((k - k0) % nk + nk) % nk + k0;
        }
        return k;
    };
    auto key = [](long long i, long long j) {
        return (static_cast<std::uint64_t>(i & 0xFFFFFFFF) << 32) | static_cast<std::uint64_t>(j & 0xFFFFFFFF);
    };

    std::unordered_map<std::uint64_t, Column> columns;
    double lo1 = 1e300, hi1 = -1e300, lo2 = 1e300, hi2 = -1e300, low = 1e300, high = -1e300;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid) continue;
        columns[key(lattice(coord(i, a1), a1), lattice(coord(i, a2), a2))].heights.push_back(height(i));
        lo1 = std::min(lo1, coord(i, a1)); hi1 = std::max(hi1, coord(i, a1));
        lo2 = std::min(lo2, coord(i, a2)); hi2 = std::max(hi2, coord(i, a2));
        low = std::min(low, height(i)); high = std::max(high, height(i));
    }
    if (columns.empty()) return;
    for (auto& [k, c] : columns) std::sort(c.heights.begin(), c.heights.end());

    const tait::Params eos{s.rho0, s.sound_speed};
    auto density = [&](double depth) { return static_cast<Real>(tait::density(s.rho0 * gn * depth, eos)); };
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid || !hydrostatic[i]) continue;
        const Column& c = columns.at(key(lattice(coord(i, a1), a1), lattice(coord(i, a2), a2)));
        ps.rho[i] = density(c.overburden(height(i), dp));
    }

    if (s.reach <= 0.0) return;
    const long long r = static_cast<long long>(std::ceil(s.reach / dp));
    const bool wrap1 = s.domain.periodic[a1], wrap2 = s.domain.periodic[a2];
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Boundary) continue;
        const double x1 = coord(i, a1), x2 = coord(i, a2), y = height(i);
        if (y < low - 0.5 * dp - s.reach || y > high + 0.5 * dp) continue;
        if ((!wrap1 && (x1 < lo1 - s.reach || x1 > hi1 + s.reach)) || (!wrap2 && (x2 < lo2 - s.reach || x2 > hi2 + s.reach)))
            continue;
        const long long k1 = static_cast<long long>(std::floor(x1 / dp)), k2 = static_cast<long long>(std::floor(x2 / dp));
        double depth = 0.0;
        for (long long d1 = -r; d1 <= r; ++d1)
            for (long long d2 = -r; d2 <= r; ++d2) {
                const auto it = columns.find(key(lattice((k1 + d1 + 0.5) * dp, a1), lattice((k2 + d2 + 0.5) * dp, a2)));
                if (it == columns.end()) continue;
                const Column& c = it->second;
                if (y < c.bottom() - 0.5 * dp - s.reach) continue;
                depth = std::max(depth, c.overburden(y, dp) + std::max(0.0, c.bottom() - 0.5 * dp - y));
            }
        if (depth > 0.0) ps.rho[i] = std::max(ps.rho[i], density(depth));
    }
}

}  // namespace debrisflow
