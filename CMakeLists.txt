cmake_minimum_required(VERSION 3.20)
project(pwmesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PWMESH_WERROR "Treat compiler warnings as errors" ON)
option(PWMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PWMESH_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(PWMESH_BUILD_BENCH "Build the Google Benchmark targets" ${PROJECT_IS_TOP_LEVEL})
option(PWMESH_BUILD_SAMPLES "Build the loader samples in samples/" ${PROJECT_IS_TOP_LEVEL})
option(PWMESH_TSAN "Build with ThreadSanitizer (scripts/test.sh builds only the two thread tests so)" OFF)
option(PWMESH_FUZZ "Build the libFuzzer targets in tests/fuzz/ (clang only; scripts/fuzz.sh)" OFF)

include(cmake/pwmesh_defaults.cmake)

# Every dependency is a Debian package; nothing is fetched at configure time.
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(draco CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)

# The loader is the decoder engines embed: no tinygltf, no Draco.
add_subdirectory(loader)
# The converter holds the encoder, the file readers and the pwmesh tool.
add_subdirectory(converter)

# The libFuzzer executables (tests/fuzz/CMakeLists.txt); their bodies are also
# replayed by ctests in every build (tests/CMakeLists.txt).
if(PWMESH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(PWMESH_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
# cmake --install: headers, pwmesh_loader, pwmesh_converter, find_package(pwmesh), pwmesh-loader.pc.
include(cmake/pwmesh_install.cmake)
# The loader as WebAssembly, with its JavaScript wrapper (when em++ is installed).
include(cmake/pwmesh_wasm.cmake)

if(PWMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PWMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
