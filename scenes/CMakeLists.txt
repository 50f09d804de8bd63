# Scene model, validation, loaders and built-in scenes.
add_library(hrad_scenes STATIC
  box_assembly.cpp
  builtin.cpp
  colour.cpp
  coplanar_overlaps.cpp
  cornell.cpp
  exact_scenes.cpp
  face_repair.cpp
  hard_scenes.cpp
  json_locator.cpp
  load.cpp
  mgf_loader.cpp
  mgf_primitives.cpp
  mgf_syntax.cpp
  mgf_transform.cpp
  obj_loader.cpp
  office_contacts.cpp
  office_furniture.cpp
  office_layout.cpp
  office_params.cpp
  office_scenes.cpp
  office_sink.cpp
  office_solid.cpp
  office_storey.cpp
  office_tiling.cpp
  polygon.cpp
  reference_form_factor.cpp
  scene.cpp
  scene_json.cpp
  scene_text.cpp
)
target_link_libraries(hrad_scenes PUBLIC nlohmann_json::nlohmann_json)
# The office generators promise bit-identical scenes everywhere: no fused multiply-adds
# (GCC's ISO mode already keeps them out; clang's default does not).
set_source_files_properties(office_contacts.cpp office_furniture.cpp office_layout.cpp
  office_params.cpp office_scenes.cpp office_sink.cpp office_solid.cpp office_storey.cpp
  office_tiling.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The double-precision build, so OBJ coordinates keep every digit.
find_package(tinyobjloader REQUIRED)
target_link_libraries(hrad_scenes PRIVATE tinyobjloader::tinyobjloader_double)
# Faces that need repair (holes, out of plane, crossing) are triangulated by CGAL's
# constrained Delaunay triangulation (header-only; exact predicates through GMP/MPFR).
find_package(CGAL REQUIRED)
target_link_libraries(hrad_scenes PRIVATE CGAL::CGAL)
