# libFuzzer targets (clang only): `scripts/fuzz` builds them and runs each for a bounded time on its seed
# corpus (tests/fuzz/corpus/<target>); a crash, a leak, a sanitizer report or a hang fails the run.
foreach(_target journal serial points cloud verdicts)
  add_executable(fuzz_${_target} ${_target}.cpp)
  feeler_project_target(fuzz_${_target})
  target_include_directories(fuzz_${_target} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/examples)
  target_compile_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                                                 -fno-omit-frame-pointer -g -O1)
  target_link_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
