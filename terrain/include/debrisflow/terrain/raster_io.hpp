#pragma once
// Raster files through GDAL: any GDAL DEM in (GeoTIFF, Arc/Info ASCII grid, ...), GeoTIFF out.
#include <array>
#include <string>
#include <vector>

#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

struct DemReadOptions {
    /// CRS to work in ("EPSG:32633", a WKT or PROJ string). Empty: the DEM's own CRS if it is
    /// projected, the UTM zone of the DEM's centre if it is geographic. A DEM without a CRS takes
    /// this one (and needs it).
    std::string target_crs;
};

/// Reads band 1 of a raster DEM; geographic DEMs are reprojected (bilinear) to a metric CRS.
/// Throws TerrainError naming the file: missing or unreadable, rotated geotransform, no CRS,
/// non-metre units.
Raster read_dem(const std::string& path, const DemReadOptions& options = {});

/// Writes a single-band Float32 GeoTIFF (deflate) with the raster's CRS and geotransform;
/// NaN becomes the nodata value -9999. Atomic: written beside, then renamed (write_map_geotiff
/// without a unit or classes).
void write_geotiff(const std::string& path, const Raster& raster, const std::string& description = "");

/// How a result map is written for GIS use (write_map_geotiff).
struct MapStyle {
    std::string description;  // the band's description
    std::string unit;         // the band's unit type ("m", "m/s", "Pa", "s", ...); empty for classes
    /// Class raster: Byte, values 1..classes.size() coloured by `classes` (RGB), 0 nodata (no
    /// flow or outside the area); otherwise Float32 with nodata -9999.
    std::vector<std::array<int, 3>> classes;
};

/// A Cloud Optimized GeoTIFF (GDAL's COG driver: tiled, DEFLATE, internal overviews; nearest
/// resampling for classes, average otherwise) with the band's unit, description, nodata and, for
/// class rasters, a colour table; NaN cells are nodata. Atomic (temp file + rename).
void write_map_geotiff(const std::string& path, const Raster& raster, const MapStyle& style);

/// "EPSG:32617 (WGS 84 / UTM zone 17N)" or the CRS name when it has no EPSG code.
std::string crs_label(const std::string& wkt);
/// The WKT of a CRS given by user input ("EPSG:32633", WKT, PROJ); throws TerrainError.
std::string crs_wkt_from(const std::string& user_input, const std::string& what);
/// "EPSG:326zz" (north) or "EPSG:327zz" (south) for a longitude/latitude in degrees.
std::string utm_crs_for(double lon_deg, double lat_deg);
/// True if both WKTs name the same CRS.
bool same_crs(const std::string& wkt_a, const std::string& wkt_b);

}  // namespace debrisflow
