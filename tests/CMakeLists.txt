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

# The installed package: cmake --install into a scratch prefix, then samples/ and
# a converter consumer built against it (tests/package_test.cmake).
set(PWMESH_PACKAGE_TEST_FLAGS "")
if(PWMESH_SANITIZE)
  set(PWMESH_PACKAGE_TEST_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME package_install_and_build_samples
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${PROJECT_BINARY_DIR}/package-test -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DEXTRA_FLAGS=${PWMESH_PACKAGE_TEST_FLAGS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
set_tests_properties(package_install_and_build_samples PROPERTIES TIMEOUT 600)

# scripts/decoder_ab.sh builds this revision's decoder and the working tree's
# into one process; on a bundled sample, both must give the same mesh. Not in
# the sanitizer build: the script compiles its own optimized decoders.
if(NOT PWMESH_SANITIZE)
  add_test(NAME decoder_ab_script
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/decoder_ab.sh --base HEAD --pairs 2 --pwmesh $<TARGET_FILE:pwmesh>
            ${PROJECT_SOURCE_DIR}/samples/spot.obj)
  set_tests_properties(decoder_ab_script PROPERTIES TIMEOUT 600
    PASS_REGULAR_EXPRESSION "spot\\.pwm \\|[^\n]*\\| yes \\|"
    FAIL_REGULAR_EXPRESSION "\\| NO \\|")
endif()
