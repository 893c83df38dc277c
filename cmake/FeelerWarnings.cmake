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
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
    # float-cast-overflow: gcc leaves it out of "undefined" (clang has it), and a NaN or huge float turned
    # into an integer is exactly what bad clouds bring.
    target_link_options(${target} PRIVATE -fsanitize=address,undefined,float-cast-overflow)
  endif()
  if(FEELER_SANITIZE_THREAD)  # the threads of core/execution.hpp: tests/parallel (docs/decisions.md "Two cores")
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  endif()
endfunction()
