# libFuzzer executables, with PWMESH_FUZZ=ON and clang (scripts/fuzz.sh builds
# them in build/fuzz with ASan and UBSan). The same sources are built with
# replay_main.cpp in every build by tests/CMakeLists.txt.
add_executable(loader_fuzzer loader_fuzzer.cpp)
target_link_libraries(loader_fuzzer PRIVATE pwmesh_loader)
add_executable(mesh_reader_fuzzer mesh_reader_fuzzer.cpp)
target_link_libraries(mesh_reader_fuzzer PRIVATE pwmesh_converter)
foreach(t loader_fuzzer mesh_reader_fuzzer)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  pwmesh_target_defaults(${t})
endforeach()
