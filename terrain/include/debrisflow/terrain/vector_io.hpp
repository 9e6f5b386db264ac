#pragma once
// Vector layers through OGR (GeoJSON, Shapefile, GeoPackage, ...): the polygons, lines and
// attributes users draw in QGIS, transformed into the working CRS.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/terrain/polygon.hpp"
#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

struct Feature {
    std::map<std::string, std::string> attributes;  // field name -> value as text
    std::vector<Polygon> polygons;                  // (multi)polygons
    std::vector<Polyline> lines;                    // (multi)linestrings
    std::vector<Point2> points;
    /// Attribute value or "" (names compare case-insensitively).
    std::string attribute(const std::string& name) const;
};

/// Reads every feature of a layer (the first one when `layer` is empty). Coordinates are
/// transformed from the layer's CRS into `target_wkt`; a layer without a CRS is taken to be in
/// it already. Throws TerrainError naming the file (missing, unreadable, no such layer, CRS
/// that cannot be transformed).
std::vector<Feature> read_features(const std::string& path, const std::string& target_wkt, const std::string& layer = "");

/// A feature to write: polygons (a polygon layer's; several: a multipolygon) or a line, with
/// text and number attributes (a number without a value is null). Every feature of a layer has
/// the same attributes in the same order.
struct VectorFeature {
    std::vector<Polygon> polygons;
    Polyline line;
    std::vector<std::pair<std::string, std::string>> texts;
    std::vector<std::pair<std::string, std::optional<double>>> numbers;
};
struct VectorLayer {
    std::string name;
    bool lines = false;  // line geometry (else polygons)
    std::vector<VectorFeature> features;
    std::string qml;     // a QGIS style (qgis_style.hpp): in a GeoPackage, its layer_styles table
};
/// Writes the layers into one file in the CRS `wkt`: a GeoPackage (any number of layers) or
/// GeoJSON (one layer), by the extension; atomic.
void write_vector_layers(const std::string& path, const std::string& wkt, const std::vector<VectorLayer>& layers);

/// Writes polygons (with one "name" attribute each) as a GeoJSON or GeoPackage layer (by the
/// extension) in the CRS `wkt`; atomic.
void write_polygons(const std::string& path, const std::vector<std::pair<std::string, Polygon>>& polygons,
                    const std::string& wkt, const std::string& layer_name);

/// The cells of `mask` with value > 0.5 as polygons (outer rings and holes along the cell
/// edges), in the mask's map coordinates.
std::vector<Polygon> mask_polygons(const Raster& mask);

/// The connected regions (4-neighbour) of the cells of `mask` with value > 0.5, each region of
/// at least `min_area_m2` one polygon (a region with holes: one polygon with its holes; GDAL may
/// split a region that touches itself only at a corner) with attributes region (1..n), value (1),
/// area_m2 (its cells' area) and max_depth_m (the largest of `value` over its cells); smaller
/// regions are left out. GeoJSON or GeoPackage by the extension; atomic. Returns the regions kept.
std::size_t write_region_polygons(const std::string& path, const Raster& mask, const Raster& value, double min_area_m2,
                                  const std::string& layer_name);
/// The same regions as a layer to write (with the number of regions kept).
std::pair<VectorLayer, std::size_t> region_layer(const Raster& mask, const Raster& value, double min_area_m2,
                                                 const std::string& layer_name);

}  // namespace debrisflow
