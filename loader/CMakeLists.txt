# pwmesh::loader — the decoder library. Depends on nothing but the C++ standard library.
file(GLOB PWMESH_LOADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pwmesh_loader ${PWMESH_LOADER_SOURCES})
add_library(pwmesh::loader ALIAS pwmesh_loader)
set_target_properties(pwmesh_loader PROPERTIES OUTPUT_NAME pwmesh_loader EXPORT_NAME loader)
target_include_directories(pwmesh_loader PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(pwmesh_loader PUBLIC cxx_std_17)
pwmesh_target_defaults(pwmesh_loader)
