# The loader as a WebAssembly module, for browsers and Node (loader/js/):
# build/<dir>/wasm/pwmesh_loader.wasm, built by Debian's emscripten (em++)
# from the same sources as pwmesh::loader. It is a standalone module: it
# imports nothing from emscripten's JavaScript runtime, so the small wrapper in
# loader/js/pwmesh_loader.mjs is all a page needs.
find_program(PWMESH_EMXX NAMES em++)
if(NOT PWMESH_EMXX)
  message(STATUS "em++ not found: the WebAssembly loader is not built (scripts/setup.sh installs emscripten)")
  return()
endif()

file(GLOB PWMESH_WASM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/loader/src/*.cpp)
file(GLOB_RECURSE PWMESH_WASM_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/loader/include/*.h ${PROJECT_SOURCE_DIR}/loader/src/*.h)
list(APPEND PWMESH_WASM_SOURCES ${PROJECT_SOURCE_DIR}/loader/wasm/struct_layout.cpp)

# Every function of the C API but the one that opens files (a page has none).
file(READ ${PROJECT_SOURCE_DIR}/loader/include/pwmesh/pwmesh_c.h PWMESH_C_HEADER)
string(REGEX MATCHALL "pwmesh_[a-z_]+\\(" PWMESH_C_FUNCTIONS "${PWMESH_C_HEADER}")
list(TRANSFORM PWMESH_C_FUNCTIONS REPLACE "\\($" "")
list(REMOVE_DUPLICATES PWMESH_C_FUNCTIONS)
list(REMOVE_ITEM PWMESH_C_FUNCTIONS pwmesh_asset_open_file)
list(TRANSFORM PWMESH_C_FUNCTIONS PREPEND "_")
list(APPEND PWMESH_C_FUNCTIONS _malloc _free)
list(JOIN PWMESH_C_FUNCTIONS "," PWMESH_WASM_EXPORTS)

# nlohmann-json's headers alone: the host's /usr/include must not shadow
# emscripten's own C library.
find_path(PWMESH_JSON_INCLUDE nlohmann/json.hpp HINTS ${nlohmann_json_DIR}/../../../include)
set(PWMESH_WASM_INCLUDE ${PROJECT_BINARY_DIR}/wasm/include)
file(MAKE_DIRECTORY ${PWMESH_WASM_INCLUDE})
file(CREATE_LINK ${PWMESH_JSON_INCLUDE}/nlohmann ${PWMESH_WASM_INCLUDE}/nlohmann SYMBOLIC)

set(PWMESH_WASM ${PROJECT_BINARY_DIR}/wasm/pwmesh_loader.wasm)
add_custom_command(OUTPUT ${PWMESH_WASM}
  COMMAND ${PWMESH_EMXX} -O3 -std=c++17 -DNDEBUG -ffp-contract=off
          -I${PROJECT_SOURCE_DIR}/loader/include -isystem ${PWMESH_WASM_INCLUDE}
          ${PWMESH_WASM_SOURCES}
          # Memory grows as levels decode; no main; only the C API is exported.
          -sSTANDALONE_WASM --no-entry -sALLOW_MEMORY_GROWTH=1 -sEXPORTED_FUNCTIONS=${PWMESH_WASM_EXPORTS}
          -o ${PWMESH_WASM}
  DEPENDS ${PWMESH_WASM_SOURCES} ${PWMESH_WASM_HEADERS} ${PROJECT_SOURCE_DIR}/cmake/pwmesh_wasm.cmake
  COMMENT "Building the WebAssembly loader (em++)"
  VERBATIM)
add_custom_target(pwmesh_wasm ALL DEPENDS ${PWMESH_WASM})
install(FILES ${PWMESH_WASM} ${PROJECT_SOURCE_DIR}/loader/js/pwmesh_loader.mjs ${PROJECT_SOURCE_DIR}/loader/js/pwmesh_worker.mjs
              ${PROJECT_SOURCE_DIR}/loader/js/GLTFProgressiveWavelet.mjs
  DESTINATION ${CMAKE_INSTALL_DATADIR}/pwmesh/js)
