#include "debrisflow/scenarios/memory_limit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "debrisflow/scenarios/case_file.hpp"

namespace debrisflow {

MemoryEstimate estimate_memory(const ParticleCounts& n) {
    MemoryEstimate m;
    m.fluid = n.fluid;
    m.boundary = n.boundary;
    const double copies = std::min(n.boundary, 1.5 * n.fluid);
    m.run_bytes = 37.0 * n.boundary + 175.0 * (n.fluid + copies) + 16.0 * n.grid_cells + n.map_bytes;
    m.setup_peak_bytes = m.run_bytes + 43.0 * (n.boundary + n.fluid) + 12.0 * n.boundary;
    return m;
}

MemoryEstimate estimate_memory(const CaseDefinition& c, std::size_t fluid, std::size_t boundary) {
    ParticleCounts n;
    n.fluid = static_cast<double>(fluid);
    n.boundary = static_cast<double>(boundary);
    if (c.terrain) {
        const TerrainScene& t = *c.terrain;
        n.grid_cells = static_cast<double>(t.columns.ground.size());
        const double cell = c.monitors.maps.cell_m;  // (as check_memory()'s estimate, terrain_scene.cpp)
        n.map_bytes = 8.0 * static_cast<double>(t.dem.z.size() + t.edited.z.size()) +
                      (cell > 0 ? 24.0 * 8.0 * n.grid_cells * c.solver.dp * c.solver.dp / (cell * cell)
                                : 9.0 * 8.0 * n.grid_cells * c.solver.dp * c.solver.dp / (t.edited.dx * t.edited.dy));
    }
    return estimate_memory(n);
}

double memory_available_bytes() {
    std::ifstream in("/proc/meminfo");
    for (std::string key; in >> key;) {
        double kib = 0;
        std::string unit;
        in >> kib >> unit;
        if (key == "MemAvailable:") return kib * 1024.0;
    }
    return 0.0;
}

double memory_limit_or_available(double max_bytes) { return max_bytes > 0 ? max_bytes : memory_available_bytes(); }

double parse_memory_size(const std::string& text, const std::string& option) {
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    std::string unit = text.substr(used);
    std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char ch) { return std::toupper(ch); });
    if (unit.size() > 1 && unit.back() == 'B') unit.pop_back();  // "GB", "GIB" -> "G", "GI"
    if (unit.size() > 1 && unit.back() == 'I') unit.pop_back();
    const std::string units = "KMGT";
    double scale = 1.0;
    if (unit.size() == 1 && units.find(unit[0]) != std::string::npos)
        scale = std::pow(1024.0, static_cast<double>(units.find(unit[0]) + 1));
    else if (!unit.empty() && unit != "B")
        used = 0;
    if (used == 0 || !std::isfinite(v) || !(v > 0))
        throw std::invalid_argument(option + " " + text + ": expected a size > 0 in bytes or with a unit (K, M, G, T; "
                                    "binary: 1G = 1024^3 bytes), e.g. 8G or 512M");
    return v * scale;
}

std::string format_bytes(double bytes) {
    static const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int k = 0;
    while (bytes >= 1024.0 && k < 6) {
        bytes /= 1024.0;
        ++k;
    }
    std::ostringstream s;
    // whole numbers from 100 up, else 3 significant digits (beyond EiB in exponent form)
    if (k == 0 || (bytes >= 100 && bytes < 1e5)) s.setf(std::ios::fixed), s.precision(0);
    else s.precision(3);
    s << bytes << " " << units[k];
    return s.str();
}

namespace {

// The engine indexes particles with 32-bit integers (sort orders, ids).
constexpr double kMaxParticles = static_cast<double>(std::numeric_limits<std::uint32_t>::max());

bool fits(const ParticleCounts& n, double limit) {
    const double all = n.fluid + n.boundary;
    return all <= kMaxParticles && estimate_memory(n).setup_peak_bytes <= limit;
}

std::string count_text(double n) {
    std::ostringstream s;
    s.precision(3);
    s << n;
    return s.str();
}

}  // namespace

void check_memory(const std::string& file, double dp, const std::function<ParticleCounts(double)>& counts_at,
                  double limit_bytes) {
    const double limit = limit_bytes > 0 ? limit_bytes : std::numeric_limits<double>::infinity();  // 0: unknown
    const ParticleCounts n = counts_at(dp);
    if (fits(n, limit)) return;
    const MemoryEstimate m = estimate_memory(n);
    const bool too_many = n.fluid + n.boundary > kMaxParticles;
    // the smallest dp that fits: the counts fall as dp grows, so bisect on log dp
    double lo = dp, hi = dp;
    for (int k = 0; k < 200 && !fits(counts_at(hi), limit); ++k) hi *= 2.0;
    if (!fits(counts_at(hi), limit)) {  // what does not shrink with dp (the DEM, the maps) is too large by itself
        std::ostringstream s;
        s << file << ": the case needs an estimated " << format_bytes(estimate_memory(counts_at(hi)).setup_peak_bytes)
          << " at any dp (the DEM and the maps alone), above the limit of " << format_bytes(limit_bytes)
          << " (--max-memory; default: the memory available): expected a smaller DEM or area of interest, or a coarser "
             "maps.cell (the flow maps' cell size)";
        throw CaseError(s.str());
    }
    for (int k = 0; k < 60; ++k) {
        const double mid = std::sqrt(lo * hi);
        if (fits(counts_at(mid), limit)) hi = mid;
        else lo = mid;
    }
    std::ostringstream s;
    s.precision(3);
    s << file << ": key 'numerics.dp': at dp = " << dp << " m the case makes about " << count_text(n.fluid + n.boundary)
      << " particles (" << count_text(n.fluid) << " fluid + " << count_text(n.boundary) << " boundary";
    if (n.grid_cells > 0) s << ", " << count_text(n.grid_cells) << " terrain columns";
    s << "), an estimated " << format_bytes(m.setup_peak_bytes) << " of memory";
    if (m.setup_peak_bytes > limit)
        s << ", above the limit of " << format_bytes(limit_bytes) << " (--max-memory; default: the memory available)";
    if (too_many) s << (m.setup_peak_bytes > limit ? ", and " : ", ") << "more particles than the " << count_text(kMaxParticles)
                    << " the engine indexes (32-bit)";
    // printed with 3 significant digits, rounded up: the dp printed fits
    const double unit = std::pow(10.0, std::floor(std::log10(hi)) - 2);
    s << ". Expected dp >= " << std::ceil(hi / unit * (1 - 1e-12)) * unit << " m (or a smaller domain, release or area of interest)";
    throw CaseError(s.str());
}

}  // namespace debrisflow
