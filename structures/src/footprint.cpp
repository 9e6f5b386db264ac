#include "debrisflow/structures/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <list>
#include <sstream>

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

namespace debrisflow {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using CPoint = K::Point_2;
using CPolygon = CGAL::Polygon_2<K>;
using CPolygonWH = CGAL::Polygon_with_holes_2<K>;

CPolygon to_cgal(const Ring& r, bool ccw) {
    CPolygon p;
    for (const Point2& q : r) p.push_back(CPoint(q.x, q.y));
    if (p.size() >= 3 && p.is_simple() && (p.orientation() == CGAL::COUNTERCLOCKWISE) != ccw) p.reverse_orientation();
    return p;
}

CPolygonWH to_cgal(const Polygon& poly) {
    CPolygonWH p(to_cgal(poly.outer, true));
    for (const Ring& h : poly.holes) p.add_hole(to_cgal(h, false));
    return p;
}

Ring from_cgal(const CPolygon& p) {
    Ring r;
    for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v)
        r.push_back({CGAL::to_double(v->x()), CGAL::to_double(v->y())});
    return r;
}

Polygon from_cgal(const CPolygonWH& p) {
    Polygon out;
    out.outer = from_cgal(p.outer_boundary());
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) out.holes.push_back(from_cgal(*h));
    return out;
}

CPolygon square(const Point2& c, double half) {
    CPolygon p;
    p.push_back(CPoint(c.x - half, c.y - half));
    p.push_back(CPoint(c.x + half, c.y - half));
    p.push_back(CPoint(c.x + half, c.y + half));
    p.push_back(CPoint(c.x - half, c.y + half));
    return p;
}

// Union of simple CCW pieces; the piece with the largest outer area is returned (the pieces of
// a buffered line are connected, so there is one).
Polygon join_all(const std::vector<CPolygon>& pieces) {
    std::list<CPolygonWH> result;
    CGAL::join(pieces.begin(), pieces.end(), std::back_inserter(result));
    if (result.empty()) return Polygon{};
    auto best = std::max_element(result.begin(), result.end(), [](const CPolygonWH& a, const CPolygonWH& b) {
        return CGAL::abs(a.outer_boundary().area()) < CGAL::abs(b.outer_boundary().area());
    });
    return from_cgal(*best);
}

void band_pieces(const Ring& line, bool closed, double half, std::vector<CPolygon>& pieces) {
    const std::size_t n = line.size();
    const std::size_t segs = closed ? n : n - 1;
    for (std::size_t k = 0; k < segs; ++k) {
        const Point2 a = line[k], b = line[(k + 1) % n];
        const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
        if (len <= 0) continue;
        const double nx = -dy / len * half, ny = dx / len * half;
        CPolygon r;
        r.push_back(CPoint(a.x + nx, a.y + ny));
        r.push_back(CPoint(a.x - nx, a.y - ny));
        r.push_back(CPoint(b.x - nx, b.y - ny));
        r.push_back(CPoint(b.x + nx, b.y + ny));
        if (r.orientation() != CGAL::COUNTERCLOCKWISE) r.reverse_orientation();
        pieces.push_back(r);
    }
    for (const Point2& v : line) pieces.push_back(square(v, half));
}

}  // namespace

bool is_simple_ring(const Ring& ring) {
    if (ring.size() < 3) return false;
    CPolygon p;
    for (const Point2& q : ring) p.push_back(CPoint(q.x, q.y));
    return p.is_simple() && p.area() != 0;
}

Polygon buffer_polyline(const Polyline& line, double half) {
    std::vector<CPolygon> pieces;
    band_pieces(line, false, half, pieces);
    return join_all(pieces);
}

Polygon grow_polygon(const Polygon& poly, double d) {
    std::vector<CPolygon> pieces;
    pieces.push_back(to_cgal(poly.outer, true));
    band_pieces(poly.outer, true, d, pieces);
    Polygon g = join_all(pieces);
    g.holes.clear();  // the band fills any pocket at the rim
    return g;
}

bool polygons_overlap(const Polygon& a, const Polygon& b) {
    const CPolygonWH pa = to_cgal(a), pb = to_cgal(b);
    std::list<CPolygonWH> inter;
    CGAL::intersection(pa, pb, std::back_inserter(inter));
    for (const auto& p : inter)
        if (p.outer_boundary().area() != 0) return true;  // touching edges only: no overlap
    return false;
}

bool polygon_within(const Polygon& inner, const std::vector<Polygon>& outer) {
    std::list<CPolygonWH> rest{to_cgal(inner)};
    for (const Polygon& o : outer) {
        const CPolygonWH po = to_cgal(o);
        std::list<CPolygonWH> next;
        for (const auto& r : rest) CGAL::difference(r, po, std::back_inserter(next));
        rest.swap(next);
    }
    for (const auto& r : rest)
        if (CGAL::to_double(r.outer_boundary().area()) > 1e-6) return false;
    return true;
}

PolylinePoint nearest_on_polyline(const Polyline& line, double x, double y) {
    PolylinePoint best{1e300, 0};
    double s0 = 0;
    for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        const Point2 a = line[k], b = line[k + 1];
        const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy, len = std::sqrt(len2);
        const double t = len2 > 0 ? std::clamp(((x - a.x) * dx + (y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
        const double d = std::hypot(x - (a.x + t * dx), y - (a.y + t * dy));
        if (d < best.distance) best = {d, s0 + t * len};
        s0 += len;
    }
    return best;
}

double polyline_length(const Polyline& line) {
    double s = 0;
    for (std::size_t k = 0; k + 1 < line.size(); ++k) s += std::hypot(line[k + 1].x - line[k].x, line[k + 1].y - line[k].y);
    return s;
}

Point2 point_at_arc(const Polyline& line, double s) {
    for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        const double len = std::hypot(line[k + 1].x - line[k].x, line[k + 1].y - line[k].y);
        if (s <= len || k + 2 == line.size()) {
            const double t = len > 0 ? std::clamp(s / len, 0.0, 1.0) : 0.0;
            return {line[k].x + t * (line[k + 1].x - line[k].x), line[k].y + t * (line[k + 1].y - line[k].y)};
        }
        s -= len;
    }
    return line.empty() ? Point2{} : line.front();
}

bool polyline_is_simple(const Polyline& line) {
    std::vector<K::Segment_2> seg;
    for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        const CPoint a(line[k].x, line[k].y), b(line[k + 1].x, line[k + 1].y);
        if (a != b) seg.emplace_back(a, b);
    }
    for (std::size_t i = 0; i < seg.size(); ++i)
        for (std::size_t j = i + 1; j < seg.size(); ++j) {
            if (j == i + 1) {  // neighbours share a vertex: they must not run back over each other
                if (CGAL::collinear(seg[i].source(), seg[i].target(), seg[j].target()) &&
                    (seg[i].to_vector() * seg[j].to_vector()) < 0)
                    return false;
                continue;
            }
            if (CGAL::do_intersect(seg[i], seg[j])) return false;
        }
    return true;
}

double body_half_width(double thickness, double dp, double support) {
    return 0.5 * std::max(thickness, std::ceil(support / dp - 1e-9) * dp);  // (as terrain_layers())
}

std::string number_text(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

}  // namespace debrisflow
