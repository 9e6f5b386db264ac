#pragma once
// The monitors' internal records (RunMonitors::Section, ::Body, ::PressurePoint), shared by
// monitors.cpp (what is recorded each step) and monitors_summary.cpp (what a run reports).
// Internal to reporting/.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "debrisflow/reporting/monitors.hpp"

namespace debrisflow {

struct RunMonitors::Section {
    std::string name;
    std::vector<std::pair<Point2, Point2>> segments;  // local coordinates
    std::vector<Point2> normals;                      // per segment, unit, downstream
    std::vector<double> arc0;                         // per segment: arc length at its start
    std::vector<Point2> along;                        // per segment: unit direction a -> b
    std::vector<double> length;                       // per segment
    double z_min, z_max;
    double threshold = -1;
    double interval_volume = 0, total_volume = 0;
    std::vector<double> bins;  // fluid volume per dp of the line in the band (reused per step)
    double max_depth = 0;      // the largest band depth over the run, of every step (not only the samples')
    bool approach = false;     // a check dam's approach section (in its design figures, not the summary's sections)
};

struct RunMonitors::Body {
    std::string name, type;
    int body = 0;
    std::array<double, 3> normal{0, 0, 0};  // zero: the horizontal force is the normal force
    double face_area = 0;                    // area of the whole face [m2]
    std::vector<std::array<Real, 3>> face;   // surface particles on the loaded side (local)
    std::vector<std::array<double, 3>> face_normal;  // per face particle: unit, out of the body towards the flow
    std::array<double, 3> impulse{0, 0, 0};  // integral of F dt over the current interval
    double peak_force = 0, peak_pressure = 0, time_of_peak = 0, time_of_peak_pressure = 0;
    int approach = -1;              // its approach section (check dams)
    double approach_distance = 0;   // [m] upstream of the crest
};

struct RunMonitors::PressurePoint {
    std::string name, structure;
    std::array<double, 3> x;  // local
    double area = 0;           // the sensor's stated area [m2]; 0: a point
    double covered_area = 0;   // the face area its particles represent [m2]
    std::vector<std::array<Real, 3>> plate;  // a sensor's face particles (local)
    double peak = 0, time_of_peak = 0;
};

}  // namespace debrisflow
