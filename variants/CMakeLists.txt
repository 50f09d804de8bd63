# Parallel strategies, their mechanisms and schedulers. An OBJECT library, so that every
# variant's and scheduler's registrar is linked into whatever uses it.
find_package(TBB REQUIRED)

# --arena mimalloc: loaded at run time, privately (variants/malloc_library.h).
find_library(HRAD_MIMALLOC NAMES libmimalloc.so.2 mimalloc REQUIRED)
get_filename_component(_mimalloc_real ${HRAD_MIMALLOC} REALPATH)

# --arena jemalloc: Debian builds jemalloc unprefixed (linking it would replace malloc for
# the whole program) and its shared library cannot be dlopen'ed (static TLS), so link a copy
# of its static library whose public names carry the prefix hrad_je_.
find_library(HRAD_JEMALLOC_PIC NAMES libjemalloc_pic.a REQUIRED)
set(_jemalloc ${CMAKE_CURRENT_BINARY_DIR}/libhrad_jemalloc.a)
add_custom_command(
  OUTPUT ${_jemalloc}
  COMMAND ${CMAKE_OBJCOPY} --redefine-syms=${CMAKE_CURRENT_SOURCE_DIR}/jemalloc_prefix.syms
          ${HRAD_JEMALLOC_PIC} ${_jemalloc}
  DEPENDS ${HRAD_JEMALLOC_PIC} ${CMAKE_CURRENT_SOURCE_DIR}/jemalloc_prefix.syms
  COMMENT "Prefixing jemalloc's public names with hrad_je_")
add_custom_target(hrad_jemalloc_prefixed DEPENDS ${_jemalloc})

add_library(hrad_variants OBJECT
  arena.cpp
  element_level.cpp
  emitter_level.cpp
  lazy_copy.cpp
  locality_scheduler.cpp
  lure.cpp
  malloc_library.cpp
  paper_scheduler.cpp
  registry.cpp
  run_common.cpp
  scheduler.cpp
  sequential.cpp
  shared_state.cpp
  stealing_scheduler.cpp
  task_manager.cpp
  tbb_scheduler.cpp
  time_account.cpp
  transfer_level.cpp
  worker_pool.cpp
)
add_dependencies(hrad_variants hrad_jemalloc_prefixed)
target_compile_definitions(hrad_variants PRIVATE HRAD_MIMALLOC_LIBRARY="${_mimalloc_real}")
target_link_libraries(hrad_variants PUBLIC hrad_solver TBB::tbb ${_jemalloc} ${CMAKE_DL_LIBS})
