# Terrain: DEM rasters and vector layers (GDAL/OGR) to boundary particles, release areas,
# raster maps out.
find_package(GDAL REQUIRED)

add_library(debrisflow_terrain
  src/columns.cpp
  src/polygon.cpp
  src/qgis_style.cpp
  src/raster_io.cpp
  src/release.cpp
  src/synthetic_catchment.cpp
  src/vector_io.cpp
)
target_include_directories(debrisflow_terrain PUBLIC include)
target_link_libraries(debrisflow_terrain PUBLIC debrisflow_core PRIVATE GDAL::GDAL)
