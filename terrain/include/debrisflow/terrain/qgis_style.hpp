#pragma once
// QGIS layer styles (.qml, QGIS 3 XML): written beside a raster or vector file with the same
// base name, QGIS applies them when the layer is opened (a GeoPackage also holds them in its
// layer_styles table). The symbology only: a pseudocolour ramp with its ends marked (">= max")
// for continuous maps, the class colours and labels for class rasters, a fill or a line.
#include <array>
#include <string>
#include <vector>

#include "debrisflow/terrain/raster.hpp"
#include "debrisflow/terrain/raster_io.hpp"

namespace debrisflow {

using Rgb8 = std::array<int, 3>;

/// A raster's style: classes (style.classes, labelled `class_labels`) as a paletted renderer,
/// otherwise a five-colour ramp from the raster's smallest to its largest finite value, labelled
/// with style.unit.
std::string raster_qml(const Raster& raster, const MapStyle& style, const std::vector<std::string>& class_labels = {});

/// A polygon layer's style: a fill of `fill` at `opacity` with a darker outline.
std::string polygon_qml(const Rgb8& fill, double opacity);
/// A line layer's style: `colour`, `width_mm` wide.
std::string line_qml(const Rgb8& colour, double width_mm);

/// "maps/x.tif" -> "maps/x.qml"
std::string qml_path(const std::string& layer_path);

}  // namespace debrisflow
