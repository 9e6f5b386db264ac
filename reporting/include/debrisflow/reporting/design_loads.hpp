#pragma once
// Design loads on a check dam from the approaching flow: the formulas of the design practice,
// evaluated from the flow depth h, velocity v and width w measured upstream of the structure, for
// comparison with the SPH load (docs/model.md "Design loads"). Pure functions over a small
// parameter struct: rho is the debris density [kg/m3], g = 9.81 m/s2, pressures in Pa, forces in N.
//
//  - hydrodynamic:        p = a rho v^2,                      F = p h w           (Hungr et al. 1984, a = 1.5)
//  - hydrostatic-type:    p = k rho g h (at the base),        F = 1/2 k rho g h^2 w (Lichtenhahn 1973, k = 7; 7-11)
//  - Hübl & Holzinger (2003): p = 5 rho v^0.8 (g h)^0.6,      F = p h w
//  - Kwan (2012, GEO Report 270), rigid barrier:
//                         F = alpha rho v^2 h w + 1/2 k rho g h^2 w,  alpha = 2.5, k = 1;  p = F / (h w)
#include <string>
#include <vector>

#include "debrisflow/reporting/compressibility_limits.hpp"  // kLoadMachWarning, with the loads

namespace debrisflow {

/// The coefficients of the formulas ([loads] in a case file) and the load-cell filter.
struct LoadSpec {
    double filter_window_s = 1.0;    // centred moving average of the face-normal force [s]
    double approach_distance_m = 0;  // approach section upstream of each dam's crest; 0: 2 x its height (>= 5 dp)
    double hydrodynamic_a = 1.5;
    double hydrostatic_k = 7.0;
    double kwan_alpha = 2.5, kwan_k = 1.0;
};

/// The approaching flow: depth [m], mean velocity towards the structure [m/s], width [m].
struct ApproachFlow {
    double depth_m = 0, velocity_ms = 0, width_m = 0;
};

struct FormulaLoad {
    std::string name;          // "hydrodynamic", "hydrostatic", "hubl_holzinger_2003", "kwan_2012"
    double pressure_Pa = 0;    // the formula's design pressure
    double force_N = 0;        // its force on the loaded face h x w
};

/// The four formulas, in the order above.
std::vector<FormulaLoad> design_formulas(const ApproachFlow& f, double rho, const LoadSpec& spec);

/// Centred moving average of a sampled series over `window` seconds (a load cell's response):
/// each sample becomes the mean over [t - window/2, t + window/2] (within the series) of the
/// series drawn as straight lines between its samples, so the sample times (a step's jitter)
/// do not move it; window <= 0 leaves the series as it is.
std::vector<double> moving_average(const std::vector<double>& t, const std::vector<double>& v, double window);

struct SeriesPeak {
    double value = 0, time_s = 0;
    bool cut_by_end = false;  // the largest raw value came within half a window of the series' end
};
/// The largest value of the series filtered by moving_average(), over the samples whose whole
/// window lies within the series (near its ends the average would hold fewer samples, and a
/// spike there would weigh more); over every sample when the series is shorter than a window.
/// When the series' largest raw value lies within half a window of its end (the run ended during
/// an impact), the samples there count too, over what of their window fits, and cut_by_end says
/// so (the figure is then a shorter window's: run longer).
SeriesPeak filtered_peak(const std::vector<double>& t, const std::vector<double>& v, double window);

}  // namespace debrisflow
