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

Polygon rectangle(double xmin, double ymin, double xmax, double ymax) {
    Polygon p;
    p.outer = {{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}};
    return p;
}

}  // namespace debrisflow
