# The loader samples: a standalone project against an installed pwmesh,
#   cmake -S samples -B build-samples -DCMAKE_PREFIX_PATH=/where/pwmesh/is/installed
# and also built inside the pwmesh tree (where pwmesh::loader already exists).
cmake_minimum_required(VERSION 3.20)
project(pwmesh_samples LANGUAGES CXX)

if(NOT TARGET pwmesh::loader)
  find_package(pwmesh 0.1 REQUIRED COMPONENTS loader)
  message(STATUS "pwmesh found in ${pwmesh_DIR}")
endif()

foreach(sample decode_levels stream_levels export_lods)
  add_executable(${sample} ${sample}.cpp)
  target_compile_features(${sample} PRIVATE cxx_std_17)
  target_link_libraries(${sample} PRIVATE pwmesh::loader)
  if(COMMAND pwmesh_target_defaults)
    pwmesh_target_defaults(${sample})
  endif()
endforeach()
