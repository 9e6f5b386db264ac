find_package(GTest REQUIRED)
include(GoogleTest)

function(debrisflow_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE debrisflow_scenarios debrisflow_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEBRISFLOW_SAMPLES="${PROJECT_SOURCE_DIR}/data-samples")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} TIMEOUT 600 DISCOVERY_TIMEOUT 60)
endfunction()

debrisflow_test(test_kernels unit test_kernels.cpp)
debrisflow_test(test_neighbour_search unit test_neighbour_search.cpp)
debrisflow_test(test_rheology unit test_rheology.cpp)
