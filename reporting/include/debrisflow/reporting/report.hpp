#pragma once
// `debrisflow report RUN_DIR`: a self-contained HTML report of one run (report/report.html,
// pictures embedded) with the PNG files beside it: hillshaded maps of the deposit with the
// inundation outline, maximum velocity, impact pressure, intensity classes and arrival time;
// hydrographs per section, force and pressure curves per structure, front position and
// velocity, the energy balance; and the tables of summary.json.
#include <string>
#include <vector>

#include "debrisflow/reporting/comparison.hpp"
#include "debrisflow/reporting/monitors.hpp"

namespace debrisflow {

/// Reads a CSV written by the monitors (header row of names, numeric rows).
Series read_series_csv(const std::string& path);

/// Writes RUN_DIR/report/report.html and its PNG files; returns the path of the HTML file.
/// Throws std::runtime_error naming the missing or unreadable file.
std::string write_run_report(const std::string& run_dir);

/// The report of a scenario matrix (OUT/report/matrix.html): the comparison table, the
/// hydrographs of all groups overlaid per section, the force curves per structure, the deposit
/// maps side by side; with `study` (a sweep over dp), the resolution study's table. Returns its path.
std::string write_matrix_report(const std::string& out_dir, const Comparison& comparison,
                                const Convergence* study = nullptr);

/// Base64 of a file's bytes (for data: URIs).
std::string base64_file(const std::string& path);

}  // namespace debrisflow
