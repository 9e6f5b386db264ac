#pragma once
// The comparison table of a scenario matrix (comparison.json / comparison.csv): one row per group
// with its figures by column, each row's change against the baseline, and the ranking. Built by
// the matrix (scenarios/matrix.hpp), read by the matrix report. The column names are made here
// only (section and structure names with the figure's suffix) and the JSON keys are spelt in
// comparison.cpp only.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace debrisflow {

/// Column names of the comparison.
namespace column {
std::string peak_discharge(const std::string& section);  // "<S>_Qm_m3s"
std::string arrival_time(const std::string& section);    // "<S>_t0_s"
std::string section_volume(const std::string& section);  // "<S>_volume_m3"
std::string peak_force(const std::string& structure);    // "<D>_peak_force_N"
std::string peak_pressure(const std::string& structure); // "<D>_peak_pressure_Pa"
std::string filtered_force(const std::string& structure); // "<D>_filtered_force_N" (design load, load-cell filtered)
std::string face_pressure(const std::string& structure);  // "<D>_face_pressure_Pa" (filtered force / approach h w)
std::string retained(const std::string& structure);      // "<D>_retained_m3"
std::string mean_deposit(const std::string& structure);  // "<B>_mean_deposit_m"
inline constexpr const char* kInundatedArea = "inundated_area_m2";
inline constexpr const char* kProtectedZoneArea = "protected_zone_inundated_area_m2";
inline constexpr const char* kIntensityHigh = "intensity_high_m2";
inline constexpr const char* kIntensityMedium = "intensity_medium_m2";
inline constexpr const char* kIntensityLow = "intensity_low_m2";
inline constexpr const char* kDepositVolume = "deposit_volume_m3";
inline constexpr const char* kMaxDepositDepth = "max_deposit_depth_m";
inline constexpr const char* kRunout = "runout_m";
inline constexpr const char* kMaxFrontVelocity = "max_front_velocity_ms";
inline constexpr const char* kOutflowMass = "outflow_mass_kg";
inline constexpr const char* kMassError = "mass_error";
}  // namespace column

using ColumnValues = std::map<std::string, std::optional<double>>;

struct ComparisonRow {
    std::string group, label, status;
    std::size_t rank = 0;  // 1 = best
    ColumnValues values, change, change_pct;
    std::optional<double> value(const std::string& column) const;
};

struct Comparison {
    std::string matrix, kind, baseline;
    std::vector<std::string> rank_by;   // columns, "-" before one ranked larger first
    std::vector<std::string> columns;   // the value columns, in table order
    std::vector<std::string> sections;  // sections with discharge columns
    std::vector<std::string> structures;  // structures with load columns
    std::vector<ComparisonRow> rows;    // in group order
    std::vector<std::string> ranking;   // group names, best first
    // per ranked column, the difference below which two groups tie (the figure's resolution:
    // docs/matrix.md "Ranking"); tied groups share a rank
    std::map<std::string, double> tie_tolerance;
};

/// The resolution of a ranked figure, from the runs' dp [m], smoothing length h [m] and monitor
/// interval [s]: an area one particle's map footprint (pi (2h)^2), a volume one particle (dp^3),
/// a discharge one particle per interval, a time one interval, a length one dp; 0 otherwise.
double ranking_resolution(const std::string& column, double dp, double h, double interval);

/// A resolution study: the figures of groups that differ only in dp (a sweep over numerics.dp),
/// from the coarsest dp to the finest, and how far the two finest lie apart. A figure is
/// converged when the finest run's value lies within `tolerance` (a fraction) of the next finest
/// run's, or no further from it than the figure's resolution there (ranking_resolution()).
struct ConvergenceRow {
    std::string column;
    std::vector<std::optional<double>> values;  // per group, coarsest first
    std::optional<double> change_pct;           // the finest against the next, % of the next (none where that is 0)
    bool measured = false;                      // either of the two finest runs has the figure
    bool converged = false;                     // false where only one of them has it
};
struct Convergence {
    std::vector<std::string> groups;  // coarsest first
    std::vector<double> dp;           // [m]
    double tolerance = 0.1;
    std::vector<ConvergenceRow> rows;  // the comparison's columns (the mass error left out)
    std::vector<std::string> not_converged() const;  // measured and not converged
    std::size_t measured() const;
    /// "N of M figures within 10% (or the figure's resolution) between dp = a and b m"
    std::string headline() const;
};
/// The study of the rows of `c`, whose runs had spacing dp[k], smoothing length h[k] and monitor
/// interval interval[k] (k the row); none unless there are two rows or more, all at different dp
/// (then they are a resolution study). Throws std::invalid_argument if a vector's size is not
/// the rows'.
std::optional<Convergence> convergence_study(const Comparison& c, const std::vector<double>& dp,
                                             const std::vector<double>& h, const std::vector<double>& interval,
                                             double tolerance = 0.1);
/// The study as CSV text: a row per figure (its value per group, the change between the two
/// finest in %, converged yes/no, or n/a where neither of the two finest runs has the figure),
/// after a row of the groups' dp.
std::string convergence_csv(const Convergence& s);

void to_json(nlohmann::json& j, const Comparison& c);
void from_json(const nlohmann::json& j, Comparison& c);

/// The rows as CSV text: rank, group, label, status, the value columns, then delta_ and pct_ columns.
std::string comparison_csv(const Comparison& c);

}  // namespace debrisflow
