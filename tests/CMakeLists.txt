find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/*_test.cpp is its own executable, named after the file.
file(GLOB PWMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${PWMESH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.cpp)
  # converter/src too: a few tests check the encoder's internal steps.
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/converter/src)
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

# The libFuzzer targets' bodies (tests/fuzz/), built with a replay main so that
# they compile and run in every build, and fed the seed files scripts/fuzz.sh
# starts from plus the regression inputs in tests/data/fuzz/ (fuzzer findings,
# each with its mode byte). The replay fails on zero files; a broken invariant
# or a sanitizer report aborts it.
add_executable(loader_fuzz_replay fuzz/loader_fuzzer.cpp fuzz/replay_main.cpp)
target_link_libraries(loader_fuzz_replay PRIVATE pwmesh_loader)
add_executable(mesh_reader_fuzz_replay fuzz/mesh_reader_fuzzer.cpp fuzz/replay_main.cpp)
target_link_libraries(mesh_reader_fuzz_replay PRIVATE pwmesh_converter)
foreach(t loader_fuzz_replay mesh_reader_fuzz_replay)
  pwmesh_target_defaults(${t})
endforeach()
# Progressive GLBs to replay, converted from bundled meshes.
set(PWMESH_FUZZ_SEED_DIR ${PROJECT_BINARY_DIR})
add_test(NAME fuzz_replay_seed_quad
  COMMAND pwmesh convert ${PROJECT_SOURCE_DIR}/tests/data/quad_uv_normal.obj ${PWMESH_FUZZ_SEED_DIR}/fuzz_seed_quad.glb)
add_test(NAME fuzz_replay_seed_spot
  COMMAND pwmesh convert ${PROJECT_SOURCE_DIR}/samples/spot.obj ${PWMESH_FUZZ_SEED_DIR}/fuzz_seed_spot.glb --fallback none)
set_tests_properties(fuzz_replay_seed_quad fuzz_replay_seed_spot PROPERTIES FIXTURES_SETUP fuzz_seeds TIMEOUT 300)
file(GLOB PWMESH_FUZZ_GOLDENS ${PROJECT_SOURCE_DIR}/tests/golden/v11/*.pwm)
file(GLOB PWMESH_FUZZ_LOADER_REGRESSIONS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/fuzz/loader/*)
add_test(NAME loader_fuzz_replay
  COMMAND loader_fuzz_replay --modes 5 ${PWMESH_FUZZ_GOLDENS} ${PROJECT_SOURCE_DIR}/samples/BoxTextured.glb
          ${PWMESH_FUZZ_SEED_DIR}/fuzz_seed_quad.glb ${PWMESH_FUZZ_SEED_DIR}/fuzz_seed_spot.glb --modes 0 ${PWMESH_FUZZ_LOADER_REGRESSIONS})
set_tests_properties(loader_fuzz_replay PROPERTIES FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300)
file(GLOB PWMESH_FUZZ_READER_SEEDS ${PROJECT_SOURCE_DIR}/tests/data/*.obj ${PROJECT_SOURCE_DIR}/tests/data/*.ply
     ${PROJECT_SOURCE_DIR}/tests/data/*.off ${PROJECT_SOURCE_DIR}/tests/data/*.coff)
file(GLOB PWMESH_FUZZ_READER_REGRESSIONS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/fuzz/readers/*)
add_test(NAME mesh_reader_fuzz_replay
  COMMAND mesh_reader_fuzz_replay --modes 5 ${PWMESH_FUZZ_READER_SEEDS} ${PROJECT_SOURCE_DIR}/samples/BoxTextured.glb
          ${PWMESH_FUZZ_SEED_DIR}/fuzz_seed_quad.glb --modes 0 ${PWMESH_FUZZ_READER_REGRESSIONS})
set_tests_properties(mesh_reader_fuzz_replay PROPERTIES FIXTURES_REQUIRED fuzz_seeds TIMEOUT 300)
