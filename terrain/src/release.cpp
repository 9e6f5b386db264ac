#include "debrisflow/terrain/release.hpp"

#include <cmath>
#include <sstream>

#include "debrisflow/core/equation_of_state_tait.hpp"
#include "debrisflow/core/particles.hpp"

namespace debrisflow {

ReleasePlan plan_release(const ColumnGrid& cols, const ReleaseSpec& spec, const std::vector<std::uint8_t>& blocked) {
    ReleasePlan plan;
    plan.count.assign(cols.ground.size(), 0);
    std::vector<std::size_t> in;
    for (int b = 0; b < cols.nj; ++b)
        for (int a = 0; a < cols.ni; ++a) {
            const std::size_t k = cols.index(a, b);
            if (!cols.inside(a, b) || !contains_any(spec.area, cols.map_x(a), cols.map_y(b))) continue;
            if (!blocked.empty() && blocked[k]) {
                std::ostringstream s;
                s.precision(10);
                s << "release: the release area overlaps a structure at map point (" << cols.map_x(a) << ", "
                  << cols.map_y(b) << ")";
                throw TerrainError(s.str());
            }
            in.push_back(k);
        }
    if (in.empty()) throw TerrainError("release: the release polygon holds no terrain column inside the area of interest");
    const double dp = cols.dp;
    plan.columns = in.size();
    plan.area_m2 = static_cast<double>(in.size()) * dp * dp;
    plan.depth_m = spec.volume > 0 ? spec.volume / plan.area_m2 : spec.depth;
    plan.requested_volume_m3 = spec.volume > 0 ? spec.volume : spec.depth * plan.area_m2;
    const double per_column = plan.depth_m / dp;
    // Dithering: column n gets round((n+1) t) - round(n t) particles.
    for (std::size_t n = 0; n < in.size(); ++n) {
        const auto c = static_cast<std::uint32_t>(std::llround((n + 1) * per_column) - std::llround(n * per_column));
        plan.count[in[n]] = c;
        plan.particles += c;
        plan.max_height_m = std::max(plan.max_height_m, c * dp);
    }
    plan.realised_volume_m3 = static_cast<double>(plan.particles) * dp * dp * dp;
    if (plan.particles == 0) {
        std::ostringstream s;
        s.precision(4);
        s << "release: the release (" << plan.requested_volume_m3 << " m3: " << plan.depth_m << " m deep over "
          << plan.area_m2 << " m2) makes no particle at dp = " << dp << " m (one particle is " << dp * dp * dp
          << " m3, one per column a depth of " << dp << " m): expected a deeper or larger release, or a smaller dp";
        throw TerrainError(s.str());
    }
    return plan;
}

void add_release_particles(ParticleSet& ps, const ColumnGrid& cols, const ReleasePlan& plan, double rho0, double g,
                           double sound_speed) {
    const double dp = cols.dp, m = rho0 * dp * dp * dp;
    const tait::Params eos{rho0, sound_speed};
    // top of the debris in a column: ground + (count + 1/2) dp
    auto top_of = [&](std::size_t k) { return cols.ground[k] - cols.frame.oz + (plan.count[k] + 0.5) * dp; };
    for (std::size_t i = 0; i < ps.size(); ++i) {  // overburden on the ground below the debris
        if (ps.kind[i] != Kind::Boundary) continue;
        int a, b;
        if (!cols.column_of(ps.x[i] + cols.frame.ox, ps.y[i] + cols.frame.oy, a, b)) continue;
        const std::size_t k = cols.index(a, b);
        if (plan.count[k] == 0) continue;
        ps.rho[i] = static_cast<Real>(tait::density(rho0 * g * (top_of(k) - ps.z[i]), eos));
    }
    for (int b = 0; b < cols.nj; ++b)
        for (int a = 0; a < cols.ni; ++a) {
            const std::size_t k = cols.index(a, b);
            const double x = cols.map_x(a) - cols.frame.ox, y = cols.map_y(b) - cols.frame.oy;
            const double z0 = cols.ground[k] - cols.frame.oz, top = top_of(k);
            for (std::uint32_t l = 1; l <= plan.count[k]; ++l) {
                const double z = z0 + l * dp;
                ps.add(x, y, z, m, tait::density(rho0 * g * (top - z), eos), Kind::Fluid, 0);
            }
        }
}

}  // namespace debrisflow
