#include "debrisflow/reporting/monitors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "debrisflow/core/kernel.hpp"
#include "debrisflow/core/neighbour_search.hpp"
#include "debrisflow/structures/footprint.hpp"
#include "debrisflow/terrain/raster_io.hpp"
#include "monitors_parts.hpp"

namespace debrisflow {

std::vector<double> Series::column(std::size_t k) const {
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(k < r.size() ? r[k] : std::numeric_limits<double>::quiet_NaN());
    return v;
}

std::vector<double> Series::column(const std::string& n) const {
    const auto it = std::find(columns.begin(), columns.end(), n);
    if (it == columns.end()) throw std::out_of_range("series " + name + " has no column " + n);
    return column(static_cast<std::size_t>(it - columns.begin()));
}

int segment_crossing(const Point2& a, const Point2& b, const Point2& p, const Point2& q, const Point2& normal,
                     double* fraction) {
    // a + s (b - a) = p + u (q - p), s, u in [0, 1]; the end of a step on the line counts once
    // (s in (0, 1]) so a particle resting on the line is not counted twice.
    const double rx = b.x - a.x, ry = b.y - a.y, sx = q.x - p.x, sy = q.y - p.y;
    const double den = rx * sy - ry * sx;
    if (std::abs(den) < 1e-300) return 0;
    const double wx = p.x - a.x, wy = p.y - a.y;
    const double s = (wx * sy - wy * sx) / den, u = (wx * ry - wy * rx) / den;
    if (!(s > 0.0 && s <= 1.0 && u >= 0.0 && u < 1.0)) return 0;
    if (fraction) *fraction = s;
    return rx * normal.x + ry * normal.y > 0 ? 1 : -1;
}

namespace {

// Positions of a subset of particles with a neighbour search for radius queries around points.
class PointCloud {
public:
    /// Cells are at least min_cell wide (keep the grid as coarse as the solver's for small radii).
    PointCloud(const ParticleSet& ps, const std::vector<std::size_t>& pick, double radius, double min_cell = 0.0)
        : radius_(radius) {
        Domain d;
        d.lo = {1e300, 1e300, 1e300};
        d.hi = {-1e300, -1e300, -1e300};
        for (std::size_t i : pick) {
            const double p[3] = {ps.x[i], ps.y[i], ps.z[i]};
            for (int a = 0; a < 3; ++a) {
                d.lo[a] = std::min(d.lo[a], p[a] - 2 * radius);
                d.hi[a] = std::max(d.hi[a], p[a] + 2 * radius);
            }
        }
        if (pick.empty()) return;
        search_ = std::make_unique<NeighbourSearch>(d, radius, min_cell);
        std::vector<Real> x, y, z;
        for (std::size_t i : pick) {
            x.push_back(ps.x[i]);
            y.push_back(ps.y[i]);
            z.push_back(ps.z[i]);
        }
        const auto order = search_->sort_order(x.data(), y.data(), z.data(), x.size());
        for (auto k : order) {
            x_.push_back(x[k]);
            y_.push_back(y[k]);
            z_.push_back(z[k]);
            index_.push_back(pick[k]);
        }
        search_->build(x_.data(), y_.data(), z_.data(), x_.size());
    }
    /// f(particle index, r^2) for every point within the radius of (px, py, pz).
    template <class F> void near(double px, double py, double pz, const F& f) const {
        if (!search_) return;
        const double r2max = radius_ * radius_;
        search_->for_each_point_neighbour(px, py, pz, x_.data(), y_.data(), z_.data(),
                                          [&](std::size_t j, Real, Real, Real, Real r2) {
                                              if (r2 <= r2max) f(index_[j], static_cast<double>(r2));
                                          });
    }
    bool any_near(double px, double py, double pz) const {
        bool hit = false;
        near(px, py, pz, [&](std::size_t, double) { hit = true; });
        return hit;
    }

private:
    double radius_;
    std::unique_ptr<NeighbourSearch> search_;
    std::vector<Real> x_, y_, z_;
    std::vector<std::size_t> index_;
};

std::vector<std::size_t> fluid_indices(const ParticleSet& ps) {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) v.push_back(i);
    return v;
}

double quantile(std::vector<double> v, double q) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

Point2 unit(double x, double y) {
    const double n = std::hypot(x, y);
    return n > 0 ? Point2{x / n, y / n} : Point2{1, 0};
}

template <class T> void put(std::ostream& o, const T& v) { o.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
template <class T> void get(std::istream& i, T& v) { i.read(reinterpret_cast<char*>(&v), sizeof(T)); }
template <class T> void put_vec(std::ostream& o, const std::vector<T>& v) {
    put(o, static_cast<std::uint64_t>(v.size()));
    o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T> void get_vec(std::istream& i, std::vector<T>& v) {
    std::uint64_t n = 0;
    get(i, n);
    if (!i || n > (1ull << 34)) throw std::runtime_error("monitor state: corrupt");
    v.resize(n);
    i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}

}  // namespace

// RunMonitors::Section, ::Body, ::PressurePoint: monitors_parts.hpp

namespace {

// A section along the local polyline `pts`, each segment's normal from `normal_of` (unit).
template <class NormalOf>
RunMonitors::Section make_section(const std::string& name, const std::vector<Point2>& pts, double z_min, double z_max,
                                  double dp, NormalOf normal_of) {
    RunMonitors::Section sec;
    sec.name = name;
    sec.z_min = z_min;
    sec.z_max = z_max;
    double length = 0;
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
        const Point2 a = pts[k], b = pts[k + 1];
        const double L = std::hypot(b.x - a.x, b.y - a.y);
        if (L <= 0) continue;
        sec.arc0.push_back(length);
        sec.segments.emplace_back(a, b);
        sec.normals.push_back(normal_of(a, b));
        sec.along.push_back({(b.x - a.x) / L, (b.y - a.y) / L});
        sec.length.push_back(L);
        length += L;
    }
    sec.bins.assign(static_cast<std::size_t>(std::ceil(length / dp)) + 1, 0.0);
    return sec;
}

}  // namespace


RunMonitors::~RunMonitors() = default;

RunMonitors::RunMonitors(MonitorContext context, const ParticleSet& ps) : case_(std::move(context)) {
    const MonitorContext& c = case_;
    const MonitorSpec& m = c.spec;
    if (c.terrain) origin_ = c.terrain->columns.frame;
    const double dp = c.solver.dp;
    volume_per_mass_ = 1.0 / c.solver.rho0;
    interval_ = m.interval_s > 0 ? m.interval_s : std::min(c.output_interval, c.end_time / 200.0);
    auto local = [&](const Point2& p) { return Point2{p.x - origin_.ox, p.y - origin_.oy}; };

    // flow path: given, or a straight line down the mean slope (terrain) / horizontal gravity
    if (!m.flow_path.empty()) {
        for (const auto& p : m.flow_path) path_.push_back(local(p));
    } else {
        Point2 dir{1, 0}, centre{0, 0};
        double reach = 0;
        if (c.terrain) {
            const ColumnGrid& g = c.terrain->columns;
            // least-squares plane z = a + b x + c y over the area of interest
            double s[6] = {0, 0, 0, 0, 0, 0}, n = 0, sz = 0, sxz = 0, syz = 0;
            for (int jb = 0; jb < g.nj; ++jb)
                for (int ia = 0; ia < g.ni; ++ia) {
                    if (!g.inside(ia, jb)) continue;
                    const double x = g.map_x(ia), y = g.map_y(jb), z = g.ground[g.index(ia, jb)];
                    n += 1;
                    s[0] += x; s[1] += y; s[2] += x * x; s[3] += y * y; s[4] += x * y;
                    sz += z; sxz += x * z; syz += y * z;
                }
            const double mx = s[0] / n, my = s[1] / n, mz = sz / n;
            const double cxx = s[2] / n - mx * mx, cyy = s[3] / n - my * my, cxy = s[4] / n - mx * my;
            const double cxz = sxz / n - mx * mz, cyz = syz / n - my * mz;
            const double det = cxx * cyy - cxy * cxy;
            if (n > 0 && std::abs(det) > 1e-12 * (cxx * cyy + 1e-300)) {
                const double b = (cxz * cyy - cyz * cxy) / det, cc = (cyz * cxx - cxz * cxy) / det;
                dir = unit(-b, -cc);
            }
            double rx = 0, ry = 0;
            const auto& rel = c.terrain->release.footprint;
            double ra = 0;
            for (const auto& poly : rel) {
                const auto [x0, y0, x1, y1] = poly.bbox();
                const double a = poly.area();
                rx += 0.5 * (x0 + x1) * a;
                ry += 0.5 * (y0 + y1) * a;
                ra += a;
            }
            centre = ra > 0 ? local({rx / ra, ry / ra}) : (n > 0 ? local({mx, my}) : Point2{0, 0});
            reach = std::hypot(g.ni * dp, g.nj * dp);
        } else {
            const auto& gv = c.solver.gravity;
            if (std::hypot(gv[0], gv[1]) > 1e-9) dir = unit(gv[0], gv[1]);
            const Domain& d = c.solver.domain;
            centre = {0.5 * (d.lo[0] + d.hi[0]), 0.5 * (d.lo[1] + d.hi[1])};
            reach = std::hypot(d.length(0), d.length(1));
        }
        path_ = {{centre.x - reach * dir.x, centre.y - reach * dir.y}, {centre.x + reach * dir.x, centre.y + reach * dir.y}};
    }
    auto path_direction = [&](const Point2& p) {
        const PolylinePoint np = nearest_on_polyline(path_, p.x, p.y);
        const double L = polyline_length(path_), e = std::min(1.0, 0.5 * L);
        const Point2 a = point_at_arc(path_, std::max(0.0, np.arc - e)), b = point_at_arc(path_, std::min(L, np.arc + e));
        return unit(b.x - a.x, b.y - a.y);
    };

    for (const auto& s : m.sections) {
        std::vector<Point2> pts;
        for (const auto& p : s.line) pts.push_back(local(p));
        Section sec = make_section(s.name, pts, s.z_min - origin_.oz, s.z_max - origin_.oz, dp, [&](const Point2& a, const Point2& b) {
            Point2 n = unit(b.y - a.y, -(b.x - a.x));
            const Point2 f = path_direction({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
            if (n.x * f.x + n.y * f.y < 0) n = {-n.x, -n.y};
            return n;
        });
        sec.threshold = s.threshold_m3s ? *s.threshold_m3s : -1.0;
        sections_.push_back(sec);
    }

    // solid bodies: dams (normal and face from their geometry), box walls with a face, basins
    const auto names = c.body_names;
    auto add_body = [&](const std::string& name, const std::string& type, int id, std::array<double, 3> n, double area) {
        Body b;
        b.name = name;
        b.type = type;
        b.body = id;
        b.normal = n;
        b.face_area = area;
        bodies_.push_back(b);
    };
    if (c.terrain) {
        for (const auto& s : c.terrain->built)
            if (s.body >= 0)
                add_body(s.name, s.type, s.body,
                         s.type == "check_dam" ? std::array<double, 3>{s.downstream[0], s.downstream[1], 0.0}
                                               : std::array<double, 3>{0, 0, 0},
                         s.type == "check_dam" ? s.face_area_m2 : 0.0);
    }
    for (const auto& f : m.faces) {
        const auto it = std::find(names.begin(), names.end(), f.body);
        add_body(f.body, "wall", static_cast<int>(it - names.begin()), f.normal, f.area_m2);
        for (std::size_t k = 0; k < sections_.size(); ++k)  // a wall's approach: one of the case's sections
            if (!f.approach_section.empty() && sections_[k].name == f.approach_section) bodies_.back().approach = static_cast<int>(k);
    }
    // an approach section upstream of each check dam: the flow whose load the design formulas
    // give (docs/model.md "Design loads"): the crest line moved upstream by the approach distance
    if (c.terrain)
        for (std::size_t bi = 0; bi < bodies_.size(); ++bi) {
            Body& b = bodies_[bi];
            const CheckDam* dam = nullptr;
            for (const auto& d : c.terrain->structures.dams)
                if (d.name == b.name) dam = &d;
            if (b.type != "check_dam" || !dam || dam->crest.size() < 2) continue;
            const double dist = m.loads.approach_distance_m > 0 ? m.loads.approach_distance_m : std::max(2.0 * dam->height, 5.0 * dp);
            const Point2 n = unit(b.normal[0], b.normal[1]);
            std::vector<Point2> pts;
            for (const auto& p : dam->crest) pts.push_back({p.x - origin_.ox - dist * n.x, p.y - origin_.oy - dist * n.y});
            const double inf = std::numeric_limits<double>::infinity();
            Section sec = make_section(b.name + "_approach", pts, -inf, inf, dp, [&](const Point2&, const Point2&) { return n; });
            sec.approach = true;
            b.approach = static_cast<int>(sections_.size());
            b.approach_distance = dist;
            sections_.push_back(sec);
        }
    // face particles: body particles with no particle of the same body one spacing upstream
    // (against the normal), their normal the body's; without a normal (a basin's walls), those
    // open towards a horizontal axis direction, that direction their normal, and of a basin only
    // those that face its inside (the flow comes from there; the outer faces carry no load)
    for (Body& b : bodies_) {
        std::vector<std::size_t> mine;
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] == Kind::Boundary && ps.body[i] == b.body) mine.push_back(i);
        const PointCloud cloud(ps, mine, 0.5 * dp, 2.0 * c.solver.h());
        const double nn = std::sqrt(b.normal[0] * b.normal[0] + b.normal[1] * b.normal[1] + b.normal[2] * b.normal[2]);
        std::vector<std::array<double, 3>> dirs;  // towards the flow
        if (nn > 0) dirs = {{-b.normal[0] / nn, -b.normal[1] / nn, -b.normal[2] / nn}};
        else dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
        const Basin* basin = nullptr;
        if (c.terrain && b.type == "basin")
            for (const auto& bs : c.terrain->structures.basins)
                if (bs.name == b.name) basin = &bs;
        for (std::size_t i : mine)
            for (const auto& d : dirs) {
                const double fx = ps.x[i] + d[0] * dp, fy = ps.y[i] + d[1] * dp, fz = ps.z[i] + d[2] * dp;
                if (cloud.any_near(fx, fy, fz)) continue;
                if (basin && !basin->area.contains(fx + origin_.ox, fy + origin_.oy)) continue;
                b.face.push_back({ps.x[i], ps.y[i], ps.z[i]});
                b.face_normal.push_back(d);
                break;
            }
        if (b.face_area <= 0) b.face_area = static_cast<double>(b.face.size()) * dp * dp;
    }
    for (const auto& p : m.pressure_points) {
        PressurePoint q;
        q.name = p.name;
        q.structure = p.structure;
        q.x = {p.point[0] - origin_.ox, p.point[1] - origin_.oy, p.point[2] - origin_.oz};
        q.area = p.area_m2;
        if (q.area > 0) {
            // a sensor: the face particles within a disc of its area around the face particle
            // nearest the point (at least that one); each stands for the face area over the count
            const Body* on = nullptr;
            for (const Body& b : bodies_)
                if (b.name == q.structure) on = &b;
            if (!on || on->face.empty())
                throw std::runtime_error("pressure_point '" + q.name + "': structure '" + q.structure + "' has no loaded face for a sensor");
            auto d2 = [&](const std::array<Real, 3>& f, const std::array<double, 3>& c) {
                return (f[0] - c[0]) * (f[0] - c[0]) + (f[1] - c[1]) * (f[1] - c[1]) + (f[2] - c[2]) * (f[2] - c[2]);
            };
            const auto centre = *std::min_element(on->face.begin(), on->face.end(), [&](const auto& a, const auto& b) {
                return d2(a, q.x) < d2(b, q.x);
            });
            const std::array<double, 3> c3{centre[0], centre[1], centre[2]};
            const double r2 = q.area / M_PI;
            for (const auto& f : on->face)
                if (d2(f, c3) <= r2) q.plate.push_back(f);
            if (q.plate.empty()) q.plate.push_back(centre);
            q.covered_area = static_cast<double>(q.plate.size()) * on->face_area / static_cast<double>(on->face.size());
        }
        points_.push_back(q);
    }

    // series
    Series sec{"sections", {"time_s"}, {}};
    for (const auto& s : sections_) sec.columns.push_back(s.name + "_Q_m3s");
    for (const auto& s : sections_) sec.columns.push_back(s.name + "_volume_m3");
    for (const auto& s : sections_) sec.columns.push_back(s.name + "_flow_depth_m");
    for (const auto& s : sections_) sec.columns.push_back(s.name + "_velocity_ms");
    for (const auto& s : sections_) sec.columns.push_back(s.name + "_width_m");
    Series st{"structures", {"time_s"}, {}};
    for (const auto& b : bodies_)
        for (const char* k : {"_Fx_N", "_Fy_N", "_Fz_N", "_Fn_N", "_wetted_area_m2", "_mean_pressure_Pa"})
            st.columns.push_back(b.name + k);
    for (const auto& p : points_) st.columns.push_back(p.structure + "_" + p.name + "_pressure_Pa");
    Series fr{"front", {"time_s", "front_position_m", "front_velocity_ms"}, {}};
    Series bal{"balance",
               {"time_s", "fluid_mass_kg", "outflow_mass_kg", "mass_error", "kinetic_energy_J", "potential_energy_J",
                "dissipated_energy_J"},
               {}};
    series_ = {sec, st, fr, bal};

    if (c.terrain) {
        const TerrainScene& t = *c.terrain;
        // map grid: the edited DEM's cells over the area of interest (or a chosen cell size)
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (const auto& p : t.aoi) {
            const auto [a, b, cc, d] = p.bbox();
            x0 = std::min(x0, a); y0 = std::min(y0, b); x1 = std::max(x1, cc); y1 = std::max(y1, d);
        }
        Raster g;
        g.crs_wkt = t.edited.crs_wkt;
        g.dx = g.dy = m.maps.cell_m > 0 ? m.maps.cell_m : t.edited.dx;
        const double ax = t.edited.x0, ay = t.edited.y0;  // snap to the DEM's cell corners
        g.x0 = m.maps.cell_m > 0 ? x0 : ax + std::floor((x0 - ax) / g.dx) * g.dx;
        g.y0 = m.maps.cell_m > 0 ? y1 : ay - std::floor((ay - y1) / g.dy) * g.dy;
        g.nx = static_cast<int>(std::ceil((x1 - g.x0) / g.dx - 1e-9));
        g.ny = static_cast<int>(std::ceil((g.y0 - y0) / g.dy - 1e-9));
        g.z.assign(static_cast<std::size_t>(g.nx) * g.ny, Raster::nodata());
        for (int r = 0; r < g.ny; ++r)
            for (int cc = 0; cc < g.nx; ++cc)
                for (const auto& p : t.aoi)
                    if (p.contains(g.centre_x(cc), g.centre_y(r))) g.at(cc, r) = 0.0;
        maps_ = std::make_unique<FlowMaps>(g, dp, c.solver.rho0, m.maps, 2.0 * c.solver.h());
    }

    // initial energy and positions
    // the previous positions by fluid id, from the lowest fluid id (the boundary's ids are not kept)
    std::uint32_t lo = UINT32_MAX, hi = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) {
            lo = std::min(lo, ps.id[i]);
            hi = std::max(hi, ps.id[i]);
        }
    id_base_ = lo == UINT32_MAX ? 0 : lo;
    const std::size_t span = lo == UINT32_MAX ? 0 : std::size_t(hi - lo) + 1;
    prev_.assign(span, {0, 0, 0});
    seen_.assign(span, 0);
    for (std::size_t i = 0; i < ps.size(); ++i)  // crossings in the first step count too
        if (ps.kind[i] == Kind::Fluid) {
            prev_[ps.id[i] - id_base_] = {ps.x[i], ps.y[i], ps.z[i]};
            seen_[ps.id[i] - id_base_] = 1;
        }
    const auto& gv = c.solver.gravity;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid) continue;
        energy0_ += ps.mass[i] * (0.5 * (double(ps.vx[i]) * ps.vx[i] + double(ps.vy[i]) * ps.vy[i] + double(ps.vz[i]) * ps.vz[i]) -
                                  (gv[0] * ps.x[i] + gv[1] * ps.y[i] + gv[2] * ps.z[i]));
    }
}

void RunMonitors::added(const ParticleSet& ps) {
    const auto& gv = case_.solver.gravity;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid || ps.id[i] < id_base_) continue;
        const std::size_t id = ps.id[i] - id_base_;
        if (id >= prev_.size()) {
            prev_.resize(id + 1, {0, 0, 0});
            seen_.resize(id + 1, 0);
        }
        prev_[id] = {ps.x[i], ps.y[i], ps.z[i]};
        seen_[id] = 1;
        energy0_ += ps.mass[i] * (0.5 * (double(ps.vx[i]) * ps.vx[i] + double(ps.vy[i]) * ps.vy[i] + double(ps.vz[i]) * ps.vz[i]) -
                                  (gv[0] * ps.x[i] + gv[1] * ps.y[i] + gv[2] * ps.z[i]));
    }
}

void RunMonitors::after_step(const Solver& s) {
    const ParticleSet& ps = s.particles();
    const Domain& d = case_.solver.domain;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid || ps.id[i] < id_base_) continue;
        const std::uint32_t id = ps.id[i] - id_base_;
        if (id >= prev_.size()) continue;  // (fluid added during the run comes through added())
        std::array<Real, 3> cur{ps.x[i], ps.y[i], ps.z[i]};
        if (seen_[id]) {
            std::array<double, 3> a{prev_[id][0], prev_[id][1], prev_[id][2]};
            for (int k = 0; k < 3; ++k)  // a jump across a periodic boundary is no motion
                if (d.periodic[k]) {
                    const double L = d.length(k);
                    if (cur[k] - a[k] > 0.5 * L) a[k] += L;
                    else if (a[k] - cur[k] > 0.5 * L) a[k] -= L;
                }
            for (Section& sec : sections_)
                for (std::size_t k = 0; k < sec.segments.size(); ++k) {
                    double f = 0;
                    const int sign = segment_crossing({a[0], a[1]}, {cur[0], cur[1]}, sec.segments[k].first,
                                                      sec.segments[k].second, sec.normals[k], &f);
                    if (!sign) continue;
                    const double z = a[2] + f * (cur[2] - a[2]);
                    if (z < sec.z_min || z > sec.z_max) continue;
                    sec.interval_volume += sign * ps.mass[i] * volume_per_mass_;
                }
        }
        prev_[id] = cur;
        seen_[id] = 1;
    }
    // the largest flow depth at the sections: a front passes a section in less than a sample interval
    if (!sections_.empty()) band_flow(s);
    const auto& f = s.body_forces();
    for (Body& b : bodies_)
        if (b.body >= 0 && static_cast<std::size_t>(b.body) < f.size())
            for (int k = 0; k < 3; ++k) b.impulse[k] += f[static_cast<std::size_t>(b.body)][k] * s.dt();
}

// Flow depth and velocity at each section, from the fluid in a band 2 dp wide along its line:
// the depth is the fluid volume per unit area of the band over 3 dp of the line, its largest
// value across the section (a volume measure: splashed particles add little, air gaps
// nothing); the velocity is the volume-weighted mean velocity across the line (downstream
// positive) of all the fluid in the band; the effective width the flow area across the line
// (the band's volume per unit band width) over the largest depth, so that depth x width is the
// flow area. One pass over the particles for every section, once per step.
const RunMonitors::BandFlow& RunMonitors::band_flow(const Solver& s) {
    if (band_step_ == s.step_count()) return band_;
    band_step_ = s.step_count();
    const ParticleSet& ps = s.particles();
    const double dp = case_.solver.dp, half = dp;
    const std::size_t n = sections_.size();
    for (auto* v : {&band_.volume, &band_.velocity, &band_.depth, &band_.width}) v->assign(n, 0.0);  // no allocation after the first
    for (Section& sec : sections_) std::fill(sec.bins.begin(), sec.bins.end(), 0.0);
    std::vector<double>& flux = band_.velocity;  // volume x velocity across, until divided below
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid) continue;
        const double v = ps.mass[i] * volume_per_mass_;
        for (std::size_t k = 0; k < n; ++k) {
            Section& sec = sections_[k];
            if (ps.z[i] < sec.z_min || ps.z[i] > sec.z_max) continue;
            for (std::size_t j = 0; j < sec.segments.size(); ++j) {
                const double px = ps.x[i] - sec.segments[j].first.x, py = ps.y[i] - sec.segments[j].first.y;
                const double along = px * sec.along[j].x + py * sec.along[j].y;
                const double across = px * sec.normals[j].x + py * sec.normals[j].y;
                if (along < 0 || along > sec.length[j] || std::abs(across) > half) continue;
                const auto bin = static_cast<std::size_t>((sec.arc0[j] + along) / dp);
                sec.bins[std::min(bin, sec.bins.size() - 1)] += v;
                band_.volume[k] += v;
                flux[k] += v * (ps.vx[i] * sec.normals[j].x + ps.vy[i] * sec.normals[j].y);
                break;
            }
        }
    }
    for (std::size_t k = 0; k < n; ++k) {
        const std::vector<double>& bins = sections_[k].bins;
        const std::size_t w = std::min<std::size_t>(3, bins.size());  // 3 dp along the line
        double& depth = band_.depth[k];
        for (std::size_t b = 0; b + w <= bins.size(); ++b) {
            double v = 0;
            for (std::size_t c = b; c < b + w; ++c) v += bins[c];
            depth = std::max(depth, v / (static_cast<double>(w) * dp * 2 * half));
        }
        const double volume = band_.volume[k];
        band_.velocity[k] = volume > 0 ? flux[k] / volume : 0.0;
        band_.width[k] = depth > 0 ? volume / (2 * half) / depth : 0.0;
        sections_[k].max_depth = std::max(sections_[k].max_depth, depth);
    }
    return band_;
}

void RunMonitors::record_sections(const Solver& solver, double t, double dt) {
    std::vector<double> row{t};
    for (Section& s : sections_) {
        row.push_back(dt > 0 ? s.interval_volume / dt : 0.0);
        s.total_volume += s.interval_volume;
        s.interval_volume = 0;
    }
    for (const Section& s : sections_) row.push_back(s.total_volume);
    const BandFlow& b = band_flow(solver);  // after_step's of this step
    for (const std::vector<double>* v : {&b.depth, &b.velocity, &b.width}) row.insert(row.end(), v->begin(), v->end());
    series_[0].rows.push_back(row);
}

void RunMonitors::record_structures(const Solver& s, double dt) {
    const ParticleSet& ps = s.particles();
    const double dp = case_.solver.dp, h = case_.solver.h();
    const auto fluid = fluid_indices(ps);
    std::vector<double> row{s.time()};
    if (!bodies_.empty()) {
        // a face particle is wetted when fluid lies in front of it: within the kernel support
        // along its normal (the boundary holds a moving flow up to about 1.5 dp off, more than
        // at rest) and within 0.75 dp across it (so the face is wetted up to the flow height,
        // not a support above it)
        const PointCloud front_cloud(ps, fluid, 2.0 * h, 2.0 * h);
        auto wetted = [&](const std::array<Real, 3>& q, const std::array<double, 3>& n) {
            bool hit = false;
            front_cloud.near(q[0], q[1], q[2], [&](std::size_t j, double r2) {
                const double d = (ps.x[j] - q[0]) * n[0] + (ps.y[j] - q[1]) * n[1] + (ps.z[j] - q[2]) * n[2];
                hit = hit || (d > 0 && r2 - d * d <= 0.5625 * dp * dp);
            });
            return hit;
        };
        for (Body& b : bodies_) {
            std::array<double, 3> F{0, 0, 0};
            for (int k = 0; k < 3; ++k) F[k] = dt > 0 ? b.impulse[k] / dt : 0.0;
            b.impulse = {0, 0, 0};
            const bool has_normal = std::abs(b.normal[0]) + std::abs(b.normal[1]) + std::abs(b.normal[2]) > 0;
            // the normal force; without a normal (a basin) the horizontal resultant, carried by
            // the wetted faces that it presses on, each by its area projected across it
            const double Fh = std::hypot(F[0], F[1]);
            const double Fn = has_normal ? F[0] * b.normal[0] + F[1] * b.normal[1] + F[2] * b.normal[2] : Fh;
            const double share = b.face.empty() ? dp * dp : b.face_area / static_cast<double>(b.face.size());
            double area = 0;
            for (std::size_t k = 0; k < b.face.size(); ++k) {
                if (!wetted(b.face[k], b.face_normal[k])) continue;
                const auto& n = b.face_normal[k];
                area += has_normal || Fh <= 0 ? share : share * std::max(0.0, -(n[0] * F[0] + n[1] * F[1]) / Fh);
            }
            const double p = area > 0 ? std::max(0.0, Fn) / area : 0.0;
            if (Fn > b.peak_force) {
                b.peak_force = Fn;
                b.time_of_peak = s.time();
            }
            if (p > b.peak_pressure) {
                b.peak_pressure = p;
                b.time_of_peak_pressure = s.time();
            }
            row.insert(row.end(), {F[0], F[1], F[2], Fn, area, p});
        }
    }
    if (!points_.empty()) {
        const Kernel w{case_.solver.numerics.kernel, h};
        const PointCloud near(ps, fluid, w.support());
        // the kernel-weighted (Shepard) mean pressure of the fluid around a point
        auto pressure_at = [&](double x, double y, double z) {
            double sw = 0, swp = 0;
            near.near(x, y, z, [&](std::size_t j, double r2) {
                const double wt = w.w(std::sqrt(r2));
                sw += wt;
                swp += wt * ps.p[j];
            });
            return sw > 0 ? swp / sw : 0.0;
        };
        for (PressurePoint& q : points_) {
            double p = 0;
            if (q.plate.empty()) {
                p = pressure_at(q.x[0], q.x[1], q.x[2]);
            } else {  // a sensor: the mean over its face particles, one without fluid in its support reading 0
                for (const auto& f : q.plate) p += std::max(0.0, pressure_at(f[0], f[1], f[2]));
                p /= static_cast<double>(q.plate.size());
            }
            if (p > q.peak) {
                q.peak = p;
                q.time_of_peak = s.time();
            }
            row.push_back(p);
        }
    }
    series_[1].rows.push_back(row);
}

std::vector<double> RunMonitors::path_coordinates(const ParticleSet& ps) const {
    std::vector<double> s;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == Kind::Fluid) s.push_back(nearest_on_polyline(path_, ps.x[i], ps.y[i]).arc);
    return s;
}

void RunMonitors::record_front(const Solver& s, double t) {
    const double front = quantile(path_coordinates(s.particles()), case_.spec.front_quantile);
    double v = 0;
    if (!have_front_) {
        front0_ = front;
        have_front_ = true;
    } else if (t > last_sample_) {
        v = (front - last_front_) / (t - last_sample_);
    }
    if (std::isfinite(v)) max_front_speed_ = std::max(max_front_speed_, v);
    last_front_ = front;
    series_[2].rows.push_back({t, front, v});
}

void RunMonitors::record_balance(const Solver& s, double t) {
    const ParticleSet& ps = s.particles();
    const auto& gv = case_.solver.gravity;
    double mass = 0, ke = 0, pe = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != Kind::Fluid) continue;
        mass += ps.mass[i];
        ke += 0.5 * ps.mass[i] * (double(ps.vx[i]) * ps.vx[i] + double(ps.vy[i]) * ps.vy[i] + double(ps.vz[i]) * ps.vz[i]);
        pe -= ps.mass[i] * (gv[0] * ps.x[i] + gv[1] * ps.y[i] + gv[2] * ps.z[i]);
    }
    // the mass at the start (no surge has started at the first sample), and now less what surges added
    const double m0 = series_[3].rows.empty() ? mass + s.outflow_mass() - s.injected_mass()
                                              : series_[3].rows.front()[1] + series_[3].rows.front()[2];
    const double err = m0 > 0 ? (mass + s.outflow_mass() - s.injected_mass() - m0) / m0 : 0.0;
    series_[3].rows.push_back({t, mass, s.outflow_mass(), err, ke, pe, energy0_ - ke - pe});
}

void RunMonitors::sample(const Solver& s) {
    const double t = s.time();
    const double dt = t - last_sample_;
    record_sections(s, t, series_[0].rows.empty() ? 0.0 : dt);
    record_structures(s, series_[1].rows.empty() ? 0.0 : dt);
    record_front(s, t);
    record_balance(s, t);
    if (maps_) maps_->sample(t, s.particles(), origin_);
    last_sample_ = t;
    while (next_sample_ <= t + 1e-12) next_sample_ += interval_;
}

// retained(), the summaries, finish() and map_rasters(): monitors_summary.cpp

std::string RunMonitors::save() const {
    std::ostringstream o(std::ios::binary);
    // the shape of the state, checked on load
    put(o, static_cast<std::uint64_t>(sections_.size()));
    put(o, static_cast<std::uint64_t>(bodies_.size()));
    put(o, static_cast<std::uint64_t>(points_.size()));
    put(o, static_cast<std::uint64_t>(maps_ ? maps_->depth().z.size() : 0));
    put(o, id_base_);
    put_vec(o, prev_);
    put_vec(o, seen_);
    for (const Section& s : sections_) {
        put(o, s.interval_volume);
        put(o, s.total_volume);
        put(o, s.max_depth);
    }
    for (const Body& b : bodies_) {
        put(o, b.impulse);
        for (double v : {b.peak_force, b.peak_pressure, b.time_of_peak, b.time_of_peak_pressure}) put(o, v);
    }
    for (const PressurePoint& p : points_) {
        put(o, p.peak);
        put(o, p.time_of_peak);
    }
    for (const Series& s : series_) {
        put(o, static_cast<std::uint64_t>(s.rows.size()));
        for (const auto& r : s.rows) put_vec(o, r);
    }
    for (double v : {next_sample_, last_sample_, energy0_, front0_, last_front_, max_front_speed_}) put(o, v);
    put(o, have_front_);
    if (maps_) maps_->save(o);
    put(o, interval_);  // (at the end: checkpoints of before 2026-12-25 end with the maps)
    return o.str();
}

void RunMonitors::load(const std::string& state) {
    std::istringstream i(state, std::ios::binary);
    std::uint64_t shape[4] = {0, 0, 0, 0};
    for (auto& v : shape) get(i, v);
    if (!i || shape[0] != sections_.size() || shape[1] != bodies_.size() || shape[2] != points_.size() ||
        shape[3] != (maps_ ? maps_->depth().z.size() : 0))
        throw std::runtime_error("the checkpoint's monitor state does not fit this case (sections, structures, pressure "
                                 "points or maps changed since it was written): run without --resume");
    get(i, id_base_);
    get_vec(i, prev_);
    get_vec(i, seen_);
    for (Section& s : sections_) {
        get(i, s.interval_volume);
        get(i, s.total_volume);
        get(i, s.max_depth);
    }
    for (Body& b : bodies_) {
        get(i, b.impulse);
        for (double* v : {&b.peak_force, &b.peak_pressure, &b.time_of_peak, &b.time_of_peak_pressure}) get(i, *v);
    }
    for (PressurePoint& p : points_) {
        get(i, p.peak);
        get(i, p.time_of_peak);
    }
    for (Series& s : series_) {
        std::uint64_t n = 0;
        get(i, n);
        if (!i || n > (1ull << 32)) throw std::runtime_error("corrupt monitor state in the checkpoint");
        s.rows.resize(n);
        for (auto& r : s.rows) get_vec(i, r);
    }
    for (double* v : {&next_sample_, &last_sample_, &energy0_, &front0_, &last_front_, &max_front_speed_}) get(i, *v);
    get(i, have_front_);
    if (maps_) maps_->load(i);
    if (!i) throw std::runtime_error("truncated monitor state in the checkpoint");
    // the sampling interval the series so far were taken at: a resume keeps it (a later end_time
    // changes the default one, end_time / 200), and one set to another value is refused (the
    // series mixed two intervals, and the summary named the second only)
    if (i.peek() != std::char_traits<char>::eof()) {
        double sampled = 0;
        get(i, sampled);
        if (!i || !(sampled > 0)) throw std::runtime_error("corrupt monitor state in the checkpoint");
        if (std::abs(sampled - interval_) > 1e-9 * sampled) {
            if (case_.spec.interval_s > 0) {
                std::ostringstream m;
                m << "monitors.interval changed since the checkpoint was written: its series were sampled every " << sampled
                  << " s, the case says " << interval_ << " s; restore it (or leave it out: a resume keeps the checkpoint's), or "
                  << "run without --resume";
                throw std::runtime_error(m.str());
            }
            interval_ = sampled;
        }
    }
}

}  // namespace debrisflow
