#include "debrisflow/terrain/release.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "debrisflow/core/equation_of_state_tait.hpp"
#include "debrisflow/core/particles.hpp"

namespace debrisflow {

namespace {

// The mean of a depth raster over the dp x dp square centred at (x, y): m x m samples with m
// enough for every cell the square covers (NaN and outside the raster count as no depth).
double column_depth(const Raster& d, double x, double y, double dp) {
    const int m = std::max(1, static_cast<int>(std::ceil(2.0 * dp / std::min(d.dx, d.dy))));
    double sum = 0;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
            int c, r;
            if (!d.cell_of(x - 0.5 * dp + (i + 0.5) * dp / m, y - 0.5 * dp + (j + 0.5) * dp / m, c, r)) continue;
            const double v = d.at(c, r);
            if (std::isfinite(v) && v > 0) sum += v;
        }
    return sum / (m * m);
}

}  // namespace

double raster_volume(const Raster& depth, const std::vector<Polygon>& within, const std::vector<Polygon>& clip) {
    double v = 0;
    for (int r = 0; r < depth.ny; ++r)
        for (int c = 0; c < depth.nx; ++c) {
            const double d = depth.at(c, r);
            if (!(std::isfinite(d) && d > 0)) continue;
            const double x = depth.centre_x(c), y = depth.centre_y(r);
            if ((within.empty() || contains_any(within, x, y)) && (clip.empty() || contains_any(clip, x, y)))
                v += d * depth.dx * depth.dy;
        }
    return v;
}

ReleasePlan plan_release(const ColumnGrid& cols, const ReleaseSpec& spec, const std::vector<std::uint8_t>& blocked) {
    ReleasePlan plan;
    plan.count.assign(cols.ground.size(), 0);
    const double dp = cols.dp;
    const Raster* raster = spec.depth_raster.get();
    std::vector<std::size_t> in;
    std::vector<double> prefix{0.0};  // a raster's running total of depth / dp over the columns
    for (int b = 0; b < cols.nj; ++b)
        for (int a = 0; a < cols.ni; ++a) {
            const std::size_t k = cols.index(a, b);
            const double x = cols.map_x(a), y = cols.map_y(b);
            if (!cols.inside(a, b) || (!spec.area.empty() && !contains_any(spec.area, x, y))) continue;
            const double d = raster ? column_depth(*raster, x, y, dp) : 0.0;
            if (raster && !(d > 0)) continue;
            if (!blocked.empty() && blocked[k]) {
                std::ostringstream s;
                s.precision(10);
                s << "the release area overlaps a structure at map point (" << x << ", " << y << ")";
                throw TerrainError(s.str());
            }
            in.push_back(k);
            if (raster) prefix.push_back(prefix.back() + d / dp);
        }
    if (in.empty())
        throw TerrainError(raster ? "the depth raster " + raster->source +
                                        " has no depth > 0 over a terrain column inside the area of interest (check its extent and CRS)"
                                  : "the release polygon holds no terrain column inside the area of interest");
    plan.columns = in.size();
    plan.area_m2 = static_cast<double>(in.size()) * dp * dp;
    if (raster) {
        plan.depth_m = prefix.back() * dp / static_cast<double>(in.size());
        plan.requested_volume_m3 = prefix.back() * dp * dp * dp;  // the columns' (the caller may state the raster's own)
    } else {
        plan.depth_m = spec.volume > 0 ? spec.volume / plan.area_m2 : spec.depth;
        plan.requested_volume_m3 = spec.volume > 0 ? spec.volume : spec.depth * plan.area_m2;
    }
    const double per_column = plan.depth_m / dp;
    // Dithering: column n gets round(S(n+1)) - round(S(n)) particles, S(n) the target of the
    // first n columns (n depth/dp for a uniform depth).
    const auto target = [&](std::size_t n) { return raster ? prefix[n] : static_cast<double>(n) * per_column; };
    for (std::size_t n = 0; n < in.size(); ++n) {
        const auto c = static_cast<std::uint32_t>(std::llround(target(n + 1)) - std::llround(target(n)));
        plan.count[in[n]] = c;
        plan.particles += c;
        plan.max_height_m = std::max(plan.max_height_m, c * dp);
    }
    plan.realised_volume_m3 = static_cast<double>(plan.particles) * dp * dp * dp;
    if (plan.particles == 0) {
        std::ostringstream s;
        s.precision(4);
        s << "the release (" << plan.requested_volume_m3 << " m3: " << plan.depth_m << " m deep over "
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
