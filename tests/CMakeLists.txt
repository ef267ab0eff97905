find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/*_test.cpp is its own executable, named after the file.
file(GLOB PWMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${PWMESH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE pwmesh_converter TinyGLTF::TinyGLTF pwmesh_draco_baseline GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    PWMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PWMESH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  pwmesh_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
