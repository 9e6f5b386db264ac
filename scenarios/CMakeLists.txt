# Case files (box-built and terrain cases), run orchestration and result files (TOML, VTK XML, CSV, JSON).
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(debrisflow_scenarios
  src/case_file.cpp
  src/checkpoint.cpp
  src/output.cpp
  src/run_case.cpp
  src/terrain_scene.cpp
)
target_include_directories(debrisflow_scenarios PUBLIC include)
target_link_libraries(debrisflow_scenarios
  PUBLIC debrisflow_structures debrisflow_terrain debrisflow_core
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML nlohmann_json::nlohmann_json PkgConfig::TOMLPLUSPLUS)
