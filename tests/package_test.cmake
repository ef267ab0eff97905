# ctest: install pwmesh into a scratch prefix, then build samples/ (and a small
# converter consumer) against it with find_package(pwmesh), and compile one
# sample with pkg-config's flags. Run as
#   cmake -DSOURCE_DIR=... -DBUILD_DIR=... -DWORK_DIR=... [-DBUILD_TYPE=...] [-DEXTRA_FLAGS=...] -P package_test.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "failed (${result}): ${command}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(expected include/pwmesh/loader.h include/pwmesh/pwmesh_c.h include/pwmesh/encoder.h lib/cmake/pwmesh/pwmeshConfig.cmake)
  if(NOT EXISTS ${prefix}/${expected})
    message(FATAL_ERROR "not installed: ${expected}")
  endif()
endforeach()

set(flags -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${prefix} "-DCMAKE_CXX_FLAGS=${EXTRA_FLAGS}"
          "-DCMAKE_EXE_LINKER_FLAGS=${EXTRA_FLAGS}")

# The samples: pwmesh::loader only.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/samples -B ${WORK_DIR}/samples ${flags})
if(NOT run_output MATCHES "pwmesh found in ${prefix}")
  message(FATAL_ERROR "samples/ did not use the installed package:\n${run_output}")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/samples -j 2)
foreach(sample decode_levels stream_levels export_lods)
  if(NOT EXISTS ${WORK_DIR}/samples/${sample})
    message(FATAL_ERROR "sample ${sample} was not built")
  endif()
endforeach()

# pwmesh::converter: its TinyGLTF, nlohmann-json and Draco dependencies come through find_dependency.
file(WRITE ${WORK_DIR}/consumer/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.20)
project(pwmesh_consumer LANGUAGES CXX)
find_package(pwmesh REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pwmesh::converter)
]=])
file(WRITE ${WORK_DIR}/consumer/main.cpp [=[
#include "pwmesh/encoder.h"
#include "pwmesh/loader.h"
int main() {
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint32_t indices[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  pwmesh::Result<pwmesh::EncodedStream> s = pwmesh::encodeMesh(positions, 4, indices, 4);
  return s.isOk() && !s->bytes.empty() ? 0 : 1;
}
]=])
run(${CMAKE_COMMAND} -S ${WORK_DIR}/consumer -B ${WORK_DIR}/consumer/build ${flags})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer/build)
run(${WORK_DIR}/consumer/build/consumer)

# pkg-config: compile a sample with nothing but the .pc file's flags.
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG)
  file(GLOB_RECURSE pc_file ${prefix}/pwmesh-loader.pc)
  get_filename_component(pc_dir "${pc_file}" DIRECTORY)
  set(ENV{PKG_CONFIG_PATH} ${pc_dir})
  run(${PKG_CONFIG} --cflags --libs pwmesh-loader)
  string(STRIP "${run_output}" pc_flags)
  separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
  separate_arguments(extra UNIX_COMMAND "${EXTRA_FLAGS}")
  run(c++ -std=c++17 ${extra} ${SOURCE_DIR}/samples/decode_levels.cpp ${pc_flags} -o ${WORK_DIR}/decode_levels_pc)
endif()
# The WebAssembly loader (when this build made it; wasm_loader_test fails
# when it did not): its wrapper and module work from the prefix alone.
if(EXISTS ${BUILD_DIR}/wasm/pwmesh_loader.wasm)
  set(js ${prefix}/share/pwmesh/js)
  foreach(expected pwmesh_loader.wasm pwmesh_loader.mjs pwmesh_worker.mjs GLTFProgressiveWavelet.mjs)
    if(NOT EXISTS ${js}/${expected})
      message(FATAL_ERROR "not installed: share/pwmesh/js/${expected}")
    endif()
  endforeach()
  file(WRITE ${WORK_DIR}/wasm_check.mjs "
import { readFileSync } from 'node:fs';
import { Worker } from 'node:worker_threads';
import { createDecoder, createWorkerDecoder } from '${js}/pwmesh_loader.mjs';
const wasm = readFileSync('${js}/pwmesh_loader.wasm');
const decoder = await createDecoder(wasm);
const status = decoder.openExtension('{').status;
if (status.name !== 'parse error') throw new Error('unexpected status ' + JSON.stringify(status));
// The installed worker script finds the installed wrapper beside it.
const worker = await createWorkerDecoder(new Worker(new URL('file://${js}/pwmesh_worker.mjs')), wasm);
const inWorker = (await worker.openExtension('{')).status;
worker.terminate();
if (inWorker.name !== 'parse error') throw new Error('unexpected status from the worker ' + JSON.stringify(inWorker));
")
  run(node ${WORK_DIR}/wasm_check.mjs)
endif()
message(STATUS "package test passed")
