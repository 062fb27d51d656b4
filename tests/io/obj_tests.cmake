# OBJ + MTL reader tests, included from tests/io/CMakeLists.txt. Fixtures are written by the
# tests into a temporary folder; the OBJ models of tests/data are read in place.
curvify_add_test(NAME curvify_obj_tests
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/obj_reader_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/obj_mtl_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/obj_triangulation_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/obj_assets_test.cpp
  LIBS curvify::io)
# The triangulation tests call the io module's private polygon_triangulation.h.
target_include_directories(curvify_obj_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/io/src)
