# What a run measures and how it is shown: the monitors (sections, structure loads, front,
# balance, flow maps, hydrograph figures), the result files (CSV, GeoTIFF, GeoPackage, HDF5,
# VTK snapshots, all written atomically) and the reports (PNG figures with cairo, HTML).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(nlohmann_json REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(debrisflow_reporting
  src/monitors/flow_maps.cpp
  src/monitors/design_loads.cpp
  src/monitors/hydrograph.cpp
  src/monitors/monitors.cpp
  src/monitors/monitors_summary.cpp
  src/files/comparison.cpp
  src/files/results_hdf5.cpp
  src/files/run_files.cpp
  src/files/run_summary.cpp
  src/files/snapshots.cpp
  src/report/plot.cpp
  src/report/report.cpp
)
target_include_directories(debrisflow_reporting PUBLIC include)
target_link_libraries(debrisflow_reporting
  PUBLIC debrisflow_structures debrisflow_terrain debrisflow_core nlohmann_json::nlohmann_json
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML PkgConfig::CAIRO HDF5::HDF5)
