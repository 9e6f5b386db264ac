# The SPH engine: Eigen and OpenMP only.
add_library(debrisflow_core
  src/atomic_file.cpp
  src/density_diffusion.cpp
  src/hydrostatic_start.cpp
  src/kernel.cpp
  src/neighbour_search.cpp
  src/parallel.cpp
  src/particle_builder.cpp
  src/particles.cpp
  src/rheology.cpp
  src/solver.cpp
  src/solver_passes.cpp
  src/static_boundary.cpp
  src/viscous_implicit.cpp
  src/wall_mirror.cpp
)
target_include_directories(debrisflow_core PUBLIC include)
target_link_libraries(debrisflow_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# errno is never read: without it the compiler may hoist, merge and vectorise the math calls of
# the per-particle laws (sin/cos of the friction angle, the power term).
target_compile_options(debrisflow_core PRIVATE -fno-math-errno)
