#include "debrisflow/reporting/flow_maps.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <string>

namespace debrisflow {

namespace {

// Calls f(cell index, overlap fraction) for every cell the side x side square centred on (x, y)
// overlaps (fractions of the square's area; the part outside the grid is left out).
template <class F> void for_each_overlap(const Raster& g, double x, double y, double side, const F& f) {
    const double h = 0.5 * side;
    // column range in grid units (u east, v south)
    const double u0 = (x - h - g.x0) / g.dx, u1 = (x + h - g.x0) / g.dx;
    const double v0 = (g.y0 - (y + h)) / g.dy, v1 = (g.y0 - (y - h)) / g.dy;
    const int c0 = std::max(0, static_cast<int>(std::floor(u0))), c1 = std::min(g.nx - 1, static_cast<int>(std::floor(u1)));
    const int r0 = std::max(0, static_cast<int>(std::floor(v0))), r1 = std::min(g.ny - 1, static_cast<int>(std::floor(v1)));
    const double per_area = 1.0 / (side * side);
    for (int r = r0; r <= r1; ++r) {
        const double oy = (std::min(v1, r + 1.0) - std::max(v0, static_cast<double>(r))) * g.dy;
        if (oy <= 0) continue;
        for (int c = c0; c <= c1; ++c) {
            const double ox = (std::min(u1, c + 1.0) - std::max(u0, static_cast<double>(c))) * g.dx;
            if (ox > 0) f(static_cast<std::size_t>(r) * g.nx + c, per_area * ox * oy);
        }
    }
}

}  // namespace

void splat_square(std::vector<double>& cells, const Raster& g, double x, double y, double side, double value) {
    for_each_overlap(g, x, y, side, [&](std::size_t k, double w) { cells[k] += value * w; });
}

int intensity_class(double h, double vh, double inundation_depth, const IntensityRule& rule) {
    auto holds = [&](double hd, double vhd) { return rule.use_and ? (h > hd && vh > vhd) : (h > hd || vh > vhd); };
    if (!(h > inundation_depth)) return 0;
    if (holds(rule.high_depth_m, rule.high_vh_m2s)) return 3;
    if (holds(rule.medium_depth_m, rule.medium_vh_m2s)) return 2;
    return 1;
}

FlowMaps::FlowMaps(const Raster& grid, double dp, double rho0, const MapSpec& spec, double support)
    : spec_(spec), dp_(dp), rho0_(rho0), radius_(spec.smoothing_radius_m < 0 ? support : spec.smoothing_radius_m) {
    // the kernel's cell offsets and their (unnormalised) 2-D Wendland C2 weights
    if (radius_ > 0) {
        const int ni = static_cast<int>(std::floor(radius_ / grid.dx)), nj = static_cast<int>(std::floor(radius_ / grid.dy));
        for (int dj = -nj; dj <= nj; ++dj)
            for (int di = -ni; di <= ni; ++di) {
                const double q = std::hypot(di * grid.dx, dj * grid.dy) / radius_;
                if (q < 1) kernel_.push_back({di, dj, std::pow(1 - q, 4) * (1 + 4 * q)});
            }
    }
    Raster zero = grid;
    for (double& v : zero.z) v = std::isfinite(v) ? 0.0 : Raster::nodata();
    depth_ = max_depth_ = max_speed_ = max_pressure_ = max_vh_ = zero;
    arrival_ = grid.like();
    vol_.assign(grid.z.size(), 0.0);
    speed_ = speed2_ = vol_;
    if (kernel_.size() > 1) smooth_vol_ = smooth_speed_ = smooth_speed2_ = vol_;
}

void FlowMaps::sample(double t, const ParticleSet& ps, const LocalFrame& o) {
    std::fill(vol_.begin(), vol_.end(), 0.0);
    std::fill(speed_.begin(), speed_.end(), 0.0);
    std::fill(speed2_.begin(), speed2_.end(), 0.0);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid) continue;
        // debris over the area of interest only: what fell beyond its edge (summary.json
        // outside_area_kg) is not on the ground of the maps, and its kernel reached back into
        // the area's edge cells (the deposit counted 96 of its 192 m3)
        if (!over_area(ps.x[i] + o.ox, ps.y[i] + o.oy)) continue;
        const double v = ps.mass[i] / rho0_;
        const double u2 = double(ps.vx[i]) * ps.vx[i] + double(ps.vy[i]) * ps.vy[i] + double(ps.vz[i]) * ps.vz[i];
        const double speed = std::sqrt(u2);
        for_each_overlap(depth_, ps.x[i] + o.ox, ps.y[i] + o.oy, dp_, [&](std::size_t k, double w) {
            vol_[k] += v * w;
            speed_[k] += v * speed * w;
            speed2_[k] += v * u2 * w;
        });
    }
    if (kernel_.size() > 1) smooth();
    const double area = depth_.dx * depth_.dy;
    for (std::size_t k = 0; k < vol_.size(); ++k) {
        if (!std::isfinite(depth_.z[k])) continue;
        const double h = vol_[k] / area;
        depth_.z[k] = h;
        if (vol_[k] <= 0) continue;
        const double u = speed_[k] / vol_[k], u2 = speed2_[k] / vol_[k];
        max_depth_.z[k] = std::max(max_depth_.z[k], h);
        max_speed_.z[k] = std::max(max_speed_.z[k], u);
        max_pressure_.z[k] = std::max(max_pressure_.z[k], rho0_ * u2);
        max_vh_.z[k] = std::max(max_vh_.z[k], u * h);
        if (h > spec_.inundation_depth_m && !std::isfinite(arrival_.z[k])) arrival_.z[k] = t;
    }
}

bool FlowMaps::over_area(double x, double y) const {
    int c = 0, r = 0;
    return depth_.cell_of(x, y, c, r) && std::isfinite(depth_.at(c, r));
}

double FlowMaps::mass_off_the_area(const ParticleSet& ps, const LocalFrame& o) const {
    double m = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid && !over_area(ps.x[i] + o.ox, ps.y[i] + o.oy)) m += ps.mass[i];
    return m;
}

double FlowMaps::lone_particle_depth_m() const {
    // its footprint depth, at most V / max(dp^2, cell), and after the kernel at most V times the
    // kernel's largest normalised weight (its centre's) over one cell
    const double v = dp_ * dp_ * dp_, cell = depth_.dx * depth_.dy;
    double footprint = v / std::max(dp_ * dp_, cell);
    if (kernel_.size() > 1) {
        double sum = 0;
        for (const Offset& o : kernel_) sum += o.w;
        footprint = std::min(footprint, v / cell / sum);  // the centre weight is 1
    }
    return footprint;
}

void FlowMaps::smooth() {
    // each cell's footprint volume (and its volume-weighted speeds) spread over the cells within
    // the radius, with the kernel's weights normalised over the cells inside the map: a uniform
    // field stays uniform and no volume is lost or made
    const Raster& g = depth_;
    std::fill(smooth_vol_.begin(), smooth_vol_.end(), 0.0);
    std::fill(smooth_speed_.begin(), smooth_speed_.end(), 0.0);
    std::fill(smooth_speed2_.begin(), smooth_speed2_.end(), 0.0);
    for (int r = 0; r < g.ny; ++r)
        for (int c = 0; c < g.nx; ++c) {
            const std::size_t k = static_cast<std::size_t>(r) * g.nx + c;
            if (!(vol_[k] > 0)) continue;
            // the kernel cell o of cell (c, r) as an index, or npos outside the map
            const auto target = [&](const Offset& o) {
                const int cc = c + o.di, rr = r - o.dj;
                if (cc < 0 || cc >= g.nx || rr < 0 || rr >= g.ny) return std::string::npos;
                const std::size_t t = static_cast<std::size_t>(rr) * g.nx + cc;
                return std::isfinite(g.z[t]) ? t : std::string::npos;
            };
            double sum = 0;
            for (const Offset& o : kernel_)
                if (target(o) != std::string::npos) sum += o.w;
            if (!(sum > 0)) {  // no map cell around it: it stays where it is
                smooth_vol_[k] += vol_[k];
                smooth_speed_[k] += speed_[k];
                smooth_speed2_[k] += speed2_[k];
                continue;
            }
            for (const Offset& o : kernel_) {
                const std::size_t t = target(o);
                if (t == std::string::npos) continue;
                const double w = o.w / sum;
                smooth_vol_[t] += w * vol_[k];
                smooth_speed_[t] += w * speed_[k];
                smooth_speed2_[t] += w * speed2_[k];
            }
        }
    vol_.swap(smooth_vol_);
    speed_.swap(smooth_speed_);
    speed2_.swap(smooth_speed2_);
}

Raster FlowMaps::inundation() const {
    Raster r = max_depth_;
    for (double& v : r.z)
        if (std::isfinite(v)) v = v > spec_.inundation_depth_m ? 1.0 : 0.0;
    return r;
}

Raster FlowMaps::intensity() const {
    Raster r = max_depth_;
    for (std::size_t k = 0; k < r.z.size(); ++k)
        if (std::isfinite(r.z[k]))
            r.z[k] = intensity_class(max_depth_.z[k], max_vh_.z[k], spec_.inundation_depth_m, spec_.intensity);
    return r;
}

double FlowMaps::inundated_area_m2(const Polygon* zone) const {
    double a = 0.0;
    for (int r = 0; r < max_depth_.ny; ++r)
        for (int c = 0; c < max_depth_.nx; ++c) {
            const double h = max_depth_.at(c, r);
            if (!(h > spec_.inundation_depth_m)) continue;
            if (zone && !zone->contains(max_depth_.centre_x(c), max_depth_.centre_y(r))) continue;
            a += max_depth_.dx * max_depth_.dy;
        }
    return a;
}

std::array<double, 4> FlowMaps::intensity_area_m2() const {
    std::array<double, 4> a{0, 0, 0, 0};
    const Raster cls = intensity();
    for (double v : cls.z)
        if (std::isfinite(v) && v > 0.5) a[static_cast<int>(v + 0.5)] += cls.dx * cls.dy;
    return a;
}

double FlowMaps::deposit_volume_m3() const {
    double v = 0.0;
    for (double h : depth_.z)
        if (std::isfinite(h)) v += h * depth_.dx * depth_.dy;
    return v;
}

double FlowMaps::max_deposit_depth_m() const {
    double m = 0.0;
    for (double h : depth_.z)
        if (std::isfinite(h)) m = std::max(m, h);
    return m;
}

void FlowMaps::save(std::ostream& out) const {
    for (const Raster* r : fields(*this))
        out.write(reinterpret_cast<const char*>(r->z.data()), static_cast<std::streamsize>(r->z.size() * sizeof(double)));
}

void FlowMaps::load(std::istream& in) {
    for (Raster* r : fields(*this))
        in.read(reinterpret_cast<char*>(r->z.data()), static_cast<std::streamsize>(r->z.size() * sizeof(double)));
    if (!in) throw std::runtime_error("monitor state: the map fields are truncated");
}

}  // namespace debrisflow
