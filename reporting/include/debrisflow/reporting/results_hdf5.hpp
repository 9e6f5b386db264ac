#pragma once
// The whole run in one HDF5 file (run.h5), for scripting (h5py, MATLAB, R):
//   /series/<name>/<column>   1-D float64 datasets (sections, structures, front, balance)
//   /maps/<name>              2-D float64 [rows][cols], row 0 north, NaN outside the area;
//                             attributes geotransform (GDAL order), crs_wkt, units, description
//                             and nodata (NaN)
//   / attribute summary       summary.json as text
// Datasets deflate-compressed in chunks; built in memory and written atomically.
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/reporting/monitors.hpp"
#include "debrisflow/terrain/raster.hpp"

namespace debrisflow {

void write_run_hdf5(const std::string& path, const std::vector<Series>& series,
                    const std::vector<std::pair<std::string, Raster>>& maps, const std::string& summary_json);

/// Reads one 1-D dataset (e.g. "/series/sections/S1_Q_m3s") or a 2-D map as a flat vector.
std::vector<double> read_hdf5_dataset(const std::string& path, const std::string& dataset);
/// Reads a string attribute of an object ("/" or a dataset, e.g. "/maps/max_depth").
std::string read_hdf5_string_attribute(const std::string& path, const std::string& object, const std::string& name);

}  // namespace debrisflow
