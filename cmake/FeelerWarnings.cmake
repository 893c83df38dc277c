# Warnings-as-errors and sanitizers for the project's own targets only; nothing here reaches
# consumers of feeler::feeler.
function(feeler_project_target target)
  target_link_libraries(${target} PRIVATE feeler::feeler)
  if(MSVC)
    target_compile_options(${target} PRIVATE /W4 /WX)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  endif()
  if(FEELER_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
