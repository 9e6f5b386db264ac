#pragma once
// Plan-view geometry of structures with CGAL (exact predicates and constructions): footprints
// as polygons, overlap and containment tests, distances to crest lines.
#include <string>
#include <vector>

#include "debrisflow/terrain/polygon.hpp"

namespace debrisflow {

/// The band of half-width `half` around a polyline (union of the segment rectangles and of
/// squares at the vertices), as one polygon in map coordinates.
Polygon buffer_polyline(const Polyline& line, double half);
/// A polygon grown outwards by `d` (the ring buffered by d, joined with the polygon).
Polygon grow_polygon(const Polygon& p, double d);
/// Is the ring simple (no self-intersection) with at least 3 vertices?
bool is_simple_ring(const Ring& ring);
/// Do the two polygons share interior area?
bool polygons_overlap(const Polygon& a, const Polygon& b);
/// Is `inner` inside the union of `outer`?
bool polygon_within(const Polygon& inner, const std::vector<Polygon>& outer);

struct PolylinePoint {
    double distance = 0;   // to the line [m]
    double arc = 0;        // arc length of the nearest point from the start [m]
};
/// Nearest point of a polyline to (x, y).
PolylinePoint nearest_on_polyline(const Polyline& line, double x, double y);
/// Point at arc length s along a polyline (clamped).
Point2 point_at_arc(const Polyline& line, double s);
double polyline_length(const Polyline& line);
/// Does the polyline neither cross nor touch itself, nor fold back along itself (a segment
/// running back over the one before)?
bool polyline_is_simple(const Polyline& line);

/// Half of the thickness a dam or basin wall is built with: at least the kernel support across
/// (rounded up to whole spacings dp), or the fluid would see through it.
double body_half_width(double thickness, double dp, double support);
/// A length or height for a message: 6 significant digits, no trailing zeros.
std::string number_text(double v);

}  // namespace debrisflow
