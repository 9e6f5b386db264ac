cmake_minimum_required(VERSION 3.20)
project(debrisflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Portable optimisation: x86-64-v2 (SSE4.2) runs on every x86-64 machine of the last decade.
set(DEBRISFLOW_ARCH_FLAGS "-march=x86-64-v2" CACHE STRING "Architecture flags for Release builds")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG ${DEBRISFLOW_ARCH_FLAGS}")
add_compile_options(-Wall -Wextra)

# before any find_package: CGAL's package files declare BUILD_TESTING OFF otherwise
include(CTest)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

add_subdirectory(core)
add_subdirectory(terrain)
add_subdirectory(structures)
add_subdirectory(scenarios)
add_subdirectory(app)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
