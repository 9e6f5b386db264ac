#pragma once
// Pictures for the reports, drawn with cairo into PNG files (written atomically): line charts
// (hydrographs, force and pressure curves, front) and maps (a result raster over a hillshade of
// the terrain, with outlines, lines, labels, a colour bar, a scale bar and a north arrow).
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/terrain/polygon.hpp"
#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

struct Rgb {
    double r = 0, g = 0, b = 0;
};

/// A colour ramp through evenly spaced stops; at(t) for t in [0, 1].
struct ColourRamp {
    std::vector<Rgb> stops;
    Rgb at(double t) const;
};
/// "depth" (light blue to dark blue-violet), "velocity", "pressure", "time" (viridis-like), "classes"
/// (intensity: yellow, orange, red).
ColourRamp colour_ramp(const std::string& name);
/// Colour k of a qualitative palette (curves of a chart).
Rgb palette(std::size_t k);

struct Curve {
    std::string label;
    std::vector<double> x, y;
    bool dashed = false;
};

struct Chart {
    std::string title, x_label, y_label;
    std::vector<Curve> curves;
};

void render_chart(const std::string& png, const Chart& chart, int width = 900, int height = 420);

struct MapOverlay {
    std::vector<Polygon> polygons;
    std::vector<Polyline> lines;
    std::vector<std::pair<Point2, std::string>> labels;
    Rgb colour;
    double width = 1.5;
    bool dashed = false;
    bool fill = false;  // translucent fill of the polygons
    std::string legend;
};

struct MapPicture {
    std::string title;
    const Raster* relief = nullptr;  // hillshade in [0, 1] (see hillshade())
    const Raster* values = nullptr;  // the result; NaN and values <= hide_below are not drawn
    double hide_below = 0.0;
    bool hide_by_magnitude = false;  // hide |value| <= hide_below instead (differences: both signs drawn)
    double vmin = 0, vmax = 1;
    ColourRamp ramp;
    std::string unit;
    std::vector<std::string> classes;  // discrete legend (values 1..n) instead of a colour bar
    std::vector<MapOverlay> overlays;
    std::array<double, 4> extent{0, 0, 0, 0};  // xmin, ymin, xmax, ymax (map coordinates)
};

void render_map(const std::string& png, const MapPicture& map, int width = 1100);

/// Hillshade of a DEM (sun from the north-west, 45 degrees up), 0 dark to 1 bright.
Raster hillshade(const Raster& dem);

/// "Nice" axis ticks covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace debrisflow
