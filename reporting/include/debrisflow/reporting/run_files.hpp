#pragma once
// The files of a run folder: their names (spelt here only; the run writes them, the reports and
// the matrix read them) and the writer of the monitors' files.
//   summary.json        the run's figures (run_summary.hpp)
//   timeseries.csv      per step: time, dt, kinetic energy, fluid mass, force on every body
//   sections.csv, structures.csv, front.csv, balance.csv   the monitor series
//   maps/*.tif          the flow maps (GeoTIFF on the DEM grid), maps/inundation_outline.geojson/.gpkg (the polygons),
//                       each with its QGIS style beside it (maps/*.qml)
//   results.gpkg        the run for GIS in one file: inundation, structures and sections with their
//                       figures as attributes (write_results_geopackage), styled
//   run.h5              the series and maps together (results_hdf5.hpp)
//   terrain_edited.tif, structures.geojson   the scene, for GIS
//   particles.pvd, snapshots/*.vtp           particle snapshots for ParaView (the boundary once,
//                                            snapshots/boundary.vtp, listed with every snapshot)
//   checkpoint.bin      the state to resume from
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/reporting/monitors.hpp"

namespace debrisflow {

inline constexpr const char* kSummaryFile = "summary.json";
inline constexpr const char* kTimeSeriesFile = "timeseries.csv";
inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kRunLockFile = ".lock";  // held by the process writing the folder (scenarios/folder_lock.hpp)
inline constexpr const char* kMatrixLockFile = ".matrix.lock";  // held by the matrix process of the folder
inline constexpr const char* kHdf5File = "run.h5";
inline constexpr const char* kTerrainEditedFile = "terrain_edited.tif";
inline constexpr const char* kStructuresFile = "structures.geojson";
inline constexpr const char* kSnapshotCollection = "particles.pvd";
inline constexpr const char* kSnapshotDir = "snapshots";
inline constexpr const char* kStaticSnapshot = "snapshots/boundary.vtp";  // the boundary particles, once
inline constexpr const char* kSurfaceSnapshot = "snapshots/surface.vtp";  // terrain runs: terrain and structures as a surface, once
inline constexpr const char* kProgressFile = "progress.json";
inline constexpr const char* kInundationPolygons = "maps/inundation_outline.geojson";
inline constexpr const char* kInundationGeoPackage = "maps/inundation_outline.gpkg";
inline constexpr const char* kResultsGeoPackage = "results.gpkg";

/// A monitor series' CSV file: "<name>.csv" (sections, structures, front, balance).
std::string series_file(const std::string& series_name);

struct MapFile {
    std::string name;         // also the key in RunSummary::maps->files
    std::string description;  // with its unit, written into the GeoTIFF
    std::string unit;         // the band's unit type; empty for class rasters
    std::vector<std::array<int, 3>> classes;  // class rasters: the colour of classes 1..n (Byte, colour table)
    bool nodata_where_dry = false;  // cells the flow never reached are nodata (not 0)
    std::vector<std::string> class_labels = {};  // the classes' names (QGIS styles, legends)
};
/// The flow maps a terrain run writes, in RunMonitors::map_rasters() order.
const std::vector<MapFile>& map_files();
/// The map of that name (nullptr for another).
const MapFile* map_file(const std::string& name);
/// "maps/<name>.tif"
std::string map_file_path(const std::string& name);

struct RunSummary;

/// Writes the monitors' files into the run folder: the series (CSV), the maps (GeoTIFF and the
/// inundation polygons, with their QGIS styles), results.gpkg (terrain runs: with the
/// structures' `footprints`) and run.h5 (with the summary as text). Atomic each.
void write_monitor_files(const std::string& run_dir, const RunMonitors& monitors, const RunSummary& summary,
                         const std::vector<std::pair<std::string, Polygon>>& footprints);

/// One GeoPackage of a terrain run: layers "inundation" (regions: area_m2, max_depth_m),
/// "structures" (footprints: type, peak and filtered peak force [kN], face pressure [kPa],
/// retained volume [m3], mean deposit depth [m]; null where a figure does not apply),
/// "sections" (lines: Qm [m3/s], t0 [s], time of peak [s], volume [m3], largest depth [m] and
/// velocity [m/s]) and "protected_zone" (inundated area [m2]); each layer's QGIS style in the
/// file's layer_styles table (QGIS applies it on opening).
void write_results_geopackage(const std::string& path, const RunMonitors& monitors, const RunSummary& summary,
                              const std::vector<std::pair<std::string, Polygon>>& footprints);

}  // namespace debrisflow
