# Case files (box-built and terrain cases), run orchestration and result files (TOML, VTK XML, CSV, JSON).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(nlohmann_json REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(debrisflow_scenarios
  src/case_file.cpp
  src/checkpoint.cpp
  src/flow_maps.cpp
  src/hydrograph.cpp
  src/matrix.cpp
  src/matrix_run.cpp
  src/monitor_spec.cpp
  src/monitors.cpp
  src/output.cpp
  src/plot.cpp
  src/report.cpp
  src/results_hdf5.cpp
  src/run_case.cpp
  src/terrain_scene.cpp
)
target_include_directories(debrisflow_scenarios PUBLIC include)
target_link_libraries(debrisflow_scenarios
  PUBLIC debrisflow_structures debrisflow_terrain debrisflow_core
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML PkgConfig::TOMLPLUSPLUS PkgConfig::CAIRO HDF5::HDF5)
