# pwmesh::loader — the decoder library. Depends on nothing but the C++ standard
# library once built: nlohmann-json is header-only and used only inside it.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB PWMESH_LOADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pwmesh_loader ${PWMESH_LOADER_SOURCES})
add_library(pwmesh::loader ALIAS pwmesh_loader)
set_target_properties(pwmesh_loader PROPERTIES OUTPUT_NAME pwmesh_loader EXPORT_NAME loader)
target_include_directories(pwmesh_loader PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(pwmesh_loader PUBLIC cxx_std_17)
# BUILD_INTERFACE: the installed static library must not make its users find nlohmann-json.
target_link_libraries(pwmesh_loader PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
pwmesh_target_defaults(pwmesh_loader)
