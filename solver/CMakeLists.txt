add_library(hrad_solver STATIC
  allocator.cpp
  basis.cpp
  check.cpp
  direct_light.cpp
  culling.cpp
  effects.cpp
  element.cpp
  kernel.cpp
  near_cells.cpp
  options.cpp
  patch_grid.cpp
  quadrature.cpp
  render.cpp
  shooting.cpp
  solver.cpp
  sorted_list.cpp
  sync.cpp
  trace.cpp
  transfer.cpp
  transfer_gather.cpp
  transfer_oracle.cpp
  transfer_visibility.cpp
  visibility.cpp
)
# oneTBB: Embree's tasking; the scene build runs in a one-thread arena (visibility.cpp).
find_package(TBB REQUIRED)
target_link_libraries(hrad_solver PUBLIC hrad_scenes embree TBB::tbb Threads::Threads)
