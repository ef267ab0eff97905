# pwmesh::converter — the encoder, the mesh and glTF readers, and the pwmesh tool.
file(GLOB PWMESH_CONVERTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pwmesh_converter ${PWMESH_CONVERTER_SOURCES})
add_library(pwmesh::converter ALIAS pwmesh_converter)
set_target_properties(pwmesh_converter PROPERTIES OUTPUT_NAME pwmesh_converter EXPORT_NAME converter)
target_include_directories(pwmesh_converter PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# TinyGLTF must come before draco on every link line: Debian's libdraco exports
# its own bundled copy of tinygltf's symbols (see docs/dependencies.md). libdraco
# decodes KHR_draco_mesh_compression input (src/draco_primitive_decoder.cpp).
# Threads: convert encodes a scene's primitives on several threads (parallel_for.h).
find_package(Threads REQUIRED)
target_link_libraries(pwmesh_converter PUBLIC pwmesh_loader
                      PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json draco::draco Threads::Threads)
pwmesh_target_defaults(pwmesh_converter)

# The Draco baseline: libdraco behind a small interface, for compare and the tests.
file(GLOB PWMESH_DRACO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/baseline/*.cpp)
add_library(pwmesh_draco_baseline ${PWMESH_DRACO_SOURCES})
target_include_directories(pwmesh_draco_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/baseline/include)
target_link_libraries(pwmesh_draco_baseline PUBLIC pwmesh_converter PRIVATE TinyGLTF::TinyGLTF draco::draco meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)
pwmesh_target_defaults(pwmesh_draco_baseline)

file(GLOB PWMESH_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
add_executable(pwmesh ${PWMESH_TOOL_SOURCES})
target_link_libraries(pwmesh PRIVATE pwmesh_converter TinyGLTF::TinyGLTF pwmesh_draco_baseline CLI11::CLI11 nlohmann_json::nlohmann_json)
pwmesh_target_defaults(pwmesh)
