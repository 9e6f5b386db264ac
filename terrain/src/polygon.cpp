#include "debrisflow/terrain/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace debrisflow {

namespace {
bool ring_crossings(const Ring& ring, double x, double y) {
    bool inside = false;
    const std::size_t n = ring.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Point2& a = ring[i];
        const Point2& b = ring[j];
        if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) inside = !inside;
    }
    return inside;
}
}  // namespace

double signed_area(const Ring& ring) {
    double s = 0;
    const std::size_t n = ring.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) s += (ring[j].x - ring[i].x) * (ring[j].y + ring[i].y);
    return 0.5 * s;
}

bool Polygon::contains(double x, double y) const {
    if (outer.size() < 3 || !ring_crossings(outer, x, y)) return false;
    for (const Ring& h : holes)
        if (h.size() >= 3 && ring_crossings(h, x, y)) return false;
    return true;
}

double Polygon::area() const {
    double a = std::abs(signed_area(outer));
    for (const Ring& h : holes) a -= std::abs(signed_area(h));
    return a;
}

std::array<double, 4> Polygon::bbox() const {
    std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
    for (const Point2& p : outer) {
        b[0] = std::min(b[0], p.x);
        b[1] = std::min(b[1], p.y);
        b[2] = std::max(b[2], p.x);
        b[3] = std::max(b[3], p.y);
    }
    return b;
}

bool contains_any(const std::vector<Polygon>& polygons, double x, double y) {
    for (const Polygon& p : polygons)
        if (p.contains(x, y)) return true;
    return false;
}

std::array<double, 4> bbox_of(const std::vector<Polygon>& polygons) {
    std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
    for (const Polygon& p : polygons) {
        const auto q = p.bbox();
        b[0] = std::min(b[0], q[0]);
        b[1] = std::min(b[1], q[1]);
        b[2] = std::max(b[2], q[2]);
        b[3] = std::max(b[3], q[3]);
    }
    return b;
}

namespace {

double orient(const Point2& a, const Point2& b, const Point2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool on_segment(const Point2& a, const Point2& b, const Point2& p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

// Do the closed segments ab and cd meet? `at`: a point where they do.
bool segments_meet(const Point2& a, const Point2& b, const Point2& c, const Point2& d, Point2& at) {
    const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c), d4 = orient(a, b, d);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
        const double t = d1 / (d1 - d2);
        at = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        return true;
    }
    // touching or collinear overlap
    if (d1 == 0 && on_segment(c, d, a)) return at = a, true;
    if (d2 == 0 && on_segment(c, d, b)) return at = b, true;
    if (d3 == 0 && on_segment(a, b, c)) return at = c, true;
    if (d4 == 0 && on_segment(a, b, d)) return at = d, true;
    return false;
}

}  // namespace

bool ring_self_intersection(const Ring& ring, Point2& at) {
    Ring r;  // without repeated vertices (a closing point equal to the first included)
    for (const Point2& p : ring)
        if (r.empty() || p.x != r.back().x || p.y != r.back().y) r.push_back(p);
    while (r.size() > 1 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
    const std::size_t n = r.size();
    if (n < 3) return false;
    // edges sorted by their smallest x: an edge meets only the edges that start before it ends
    // (a sweep along x, not every pair: areas of interest can have 1e5 vertices)
    const auto xmin = [&](std::size_t e) { return std::min(r[e].x, r[(e + 1) % n].x); };
    const auto xmax = [&](std::size_t e) { return std::max(r[e].x, r[(e + 1) % n].x); };
    std::vector<std::size_t> order(n);
    for (std::size_t e = 0; e < n; ++e) order[e] = e;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xmin(a) < xmin(b); });
    for (std::size_t oi = 0; oi < n; ++oi)
        for (std::size_t oj = oi + 1; oj < n && xmin(order[oj]) <= xmax(order[oi]); ++oj) {
            const std::size_t i = std::min(order[oi], order[oj]), j = std::max(order[oi], order[oj]);
            const std::size_t i1 = (i + 1) % n, j1 = (j + 1) % n;
            if (j == i1 || i == j1) {  // neighbours share a vertex: they meet only if they fold back
                const Point2& shared = j == i1 ? r[j] : r[i];
                const Point2& p = j == i1 ? r[i] : r[j];
                const Point2& q = j == i1 ? r[j1] : r[i1];
                if (orient(p, shared, q) == 0 && (q.x - shared.x) * (p.x - shared.x) + (q.y - shared.y) * (p.y - shared.y) > 0) {
                    at = shared;
                    return true;
                }
                continue;
            }
            if (segments_meet(r[i], r[i1], r[j], r[j1], at)) return true;
        }
    return false;
}

Polygon rectangle(double xmin, double ymin, double xmax, double ymax) {
    Polygon p;
    p.outer = {{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}};
    return p;
}

}  // namespace debrisflow
