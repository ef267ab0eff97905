# One place for the flags every pwmesh target gets.
if(PWMESH_SANITIZE AND PWMESH_TSAN)
  message(FATAL_ERROR "PWMESH_SANITIZE and PWMESH_TSAN cannot be combined")
endif()
if(PWMESH_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(PWMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PWMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PWMESH_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Coverage for libFuzzer in every library; the fuzz executables add the
  # fuzzer's main (tests/fuzz/CMakeLists.txt). Used with PWMESH_SANITIZE.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

function(pwmesh_target_defaults target)
  # -ffp-contract=off: the spec's float output (appendix A.9) is a binary32
  # multiply, then an add; a fused multiply-add (GCC's default on targets that
  # have one, such as aarch64) would round once and give other floats.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -ffp-contract=off)
  if(PWMESH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
