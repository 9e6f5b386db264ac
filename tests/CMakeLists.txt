find_package(GTest REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GDAL REQUIRED)
include(GoogleTest)
# per-test limit [s]; the sanitizer build (scripts/sanitize.sh) raises it: its tests run 10-50x slower
set(DEBRISFLOW_TEST_TIMEOUT 600 CACHE STRING "ctest timeout of each test [s]")

# debrisflow_test(name label LIBS lib... SOURCES src...): each test links only the libraries it
# tests (and what they bring).
function(debrisflow_test name label)
  cmake_parse_arguments(T "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEBRISFLOW_SAMPLES="${PROJECT_SOURCE_DIR}/data-samples")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} TIMEOUT ${DEBRISFLOW_TEST_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

# core: label unit-core (ctest -L is a regular expression: -L unit selects these too, -L core only
# these; scripts/test.sh runs them again in a 4-lane x86-64-v2 build)
debrisflow_test(test_kernels unit-core LIBS debrisflow_core SOURCES test_kernels.cpp)
debrisflow_test(test_neighbour_search unit-core LIBS debrisflow_core SOURCES test_neighbour_search.cpp)
debrisflow_test(test_rheology unit-core LIBS debrisflow_core SOURCES test_rheology.cpp)
debrisflow_test(test_particle_arrays unit-core LIBS debrisflow_core SOURCES test_particle_arrays.cpp)
debrisflow_test(test_passes unit-core LIBS debrisflow_core SOURCES test_passes.cpp)
debrisflow_test(test_hydrostatic_start unit-core LIBS debrisflow_core SOURCES test_hydrostatic_start.cpp)
# terrain, structures
debrisflow_test(test_terrain unit LIBS debrisflow_terrain GDAL::GDAL SOURCES test_terrain.cpp)
debrisflow_test(test_structures unit LIBS debrisflow_structures SOURCES test_structures.cpp)
# scenarios (case files, runs) and reporting
debrisflow_test(test_case_file unit LIBS debrisflow_scenarios SOURCES test_case_file.cpp)
debrisflow_test(test_run_watch unit LIBS debrisflow_scenarios SOURCES test_run_watch.cpp)
debrisflow_test(test_terrain_case unit LIBS debrisflow_scenarios GDAL::GDAL SOURCES test_terrain_case.cpp)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)  # the resume test reads snapshots back
debrisflow_test(test_outputs unit LIBS debrisflow_scenarios VTK::CommonCore VTK::CommonDataModel VTK::IOXML SOURCES test_outputs.cpp)
debrisflow_test(test_dam_break verification LIBS debrisflow_scenarios SOURCES test_dam_break.cpp)
debrisflow_test(test_poiseuille verification LIBS debrisflow_scenarios Eigen3::Eigen SOURCES test_poiseuille.cpp)
debrisflow_test(test_hydrostatic verification LIBS debrisflow_scenarios SOURCES test_hydrostatic.cpp)
debrisflow_test(test_conservation verification LIBS debrisflow_scenarios SOURCES test_conservation.cpp)
debrisflow_test(test_column_collapse verification LIBS debrisflow_scenarios SOURCES test_column_collapse.cpp)
debrisflow_test(test_catchment verification LIBS debrisflow_scenarios SOURCES test_catchment.cpp)
debrisflow_test(test_monitors verification LIBS debrisflow_scenarios SOURCES test_monitors.cpp)
debrisflow_test(test_matrix verification LIBS debrisflow_scenarios SOURCES test_matrix.cpp)
target_compile_definitions(test_matrix PRIVATE DEBRISFLOW_EXE="$<TARGET_FILE:debrisflow>")
add_dependencies(test_matrix debrisflow)
debrisflow_test(test_inflow verification LIBS debrisflow_scenarios SOURCES test_inflow.cpp)
debrisflow_test(test_voellmy verification LIBS debrisflow_scenarios SOURCES test_voellmy.cpp)
debrisflow_test(test_slope_friction validation LIBS debrisflow_scenarios SOURCES test_slope_friction.cpp)
debrisflow_test(test_regression verification LIBS debrisflow_scenarios SOURCES test_regression.cpp)
target_compile_definitions(test_regression PRIVATE DEBRISFLOW_TESTS="${CMAKE_CURRENT_SOURCE_DIR}")
