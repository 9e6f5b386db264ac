#pragma once
// The thresholds above which a run's figures are not to be trusted for weakly compressible SPH
// (Mach <= 0.1, density errors go as Mach^2; docs/case-file.md [sound]). The run warns above them
// (RunWatch, run_case) and the matrix report marks the groups that passed them: one definition for both.

namespace debrisflow {

/// The largest Mach number |u|max / Cs above which pressures, loads and speeds are not trusted.
inline constexpr double kMachWarning = 0.3;
/// The largest |rho/rho0 - 1| of the fluid (and of its 99th percentile) above which the run warns.
inline constexpr double kDensityDeviationWarning = 0.03;
/// Above this Mach number the SPH loads on structures come out low: the fluid's compressibility
/// softens the impact (on the demo torrent Dam3's filtered peak force was 17% below its value at
/// Mach 0.08 when the run reached Mach 0.23; docs/verification.md, issue 14 item 2). The run warns
/// and the matrix report marks the group.
inline constexpr double kLoadMachWarning = 0.1;

}  // namespace debrisflow
