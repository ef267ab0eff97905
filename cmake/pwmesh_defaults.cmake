# One place for the flags every pwmesh target gets.
if(PWMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

function(pwmesh_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow)
  if(PWMESH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
