#pragma once
// Plane geometry in map coordinates for areas (area of interest, release, platforms, basins)
// and lines (dam crests, sections). Point-in-polygon is the even-odd crossing rule over the
// outer ring and its holes.
#include <array>
#include <string>
#include <vector>

namespace debrisflow {

struct Point2 {
    double x = 0, y = 0;
};
using Ring = std::vector<Point2>;      // closed implicitly (last point != first point)
using Polyline = std::vector<Point2>;

struct Polygon {
    Ring outer;
    std::vector<Ring> holes;
    bool contains(double x, double y) const;
    double area() const;  // outer minus holes [m2]
    std::array<double, 4> bbox() const;  // xmin, ymin, xmax, ymax
};

/// Signed area of a ring (> 0 counter-clockwise).
double signed_area(const Ring& ring);
/// Does any of the polygons contain (x, y)?
bool contains_any(const std::vector<Polygon>& polygons, double x, double y);
/// The bounding box of several polygons (xmin, ymin, xmax, ymax).
std::array<double, 4> bbox_of(const std::vector<Polygon>& polygons);
/// Does the ring cross or touch itself (edges that are not neighbours meet, or neighbours fold
/// back onto each other)? `at`: a point where it does. A self-intersecting area has no
/// well-defined inside (the even-odd rule gives a bow tie two triangles, a loop a hole).
bool ring_self_intersection(const Ring& ring, Point2& at);
/// An axis-aligned rectangle as a polygon.
Polygon rectangle(double xmin, double ymin, double xmax, double ymax);

}  // namespace debrisflow
