# Case files (TOML: box-built and terrain cases) and scene building, the run loop with its
# checkpoints, and scenario matrices (groups run as resumable child processes, compared and ranked).
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

add_library(debrisflow_scenarios
  src/case/case_file.cpp
  src/case/memory_limit.cpp
  src/case/monitor_spec_toml.cpp
  src/case/terrain_scene.cpp
  src/run/checkpoint.cpp
  src/run/fluid_sources.cpp
  src/run/folder_lock.cpp
  src/run/run_case.cpp
  src/run/run_watch.cpp
  src/matrix/matrix.cpp
  src/matrix/matrix_run.cpp
)
target_include_directories(debrisflow_scenarios PUBLIC include)
target_link_libraries(debrisflow_scenarios
  PUBLIC debrisflow_reporting debrisflow_structures debrisflow_terrain debrisflow_core nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::TOMLPLUSPLUS)
