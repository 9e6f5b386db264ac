# Structures: check dams, deposition platforms, retention basins (plan geometry with CGAL).
find_package(CGAL REQUIRED)

add_library(debrisflow_structures
  src/footprint.cpp
  src/inflow.cpp
  src/solid_bodies.cpp
  src/terrain_edits.cpp
  src/validate.cpp
)
target_include_directories(debrisflow_structures PUBLIC include)
target_link_libraries(debrisflow_structures PUBLIC debrisflow_terrain PRIVATE CGAL::CGAL)
