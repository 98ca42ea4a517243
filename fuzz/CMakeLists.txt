# libFuzzer targets (docs/fuzzing.md): the readers of every input icedem takes, built with
# AddressSanitizer and UndefinedBehaviorSanitizer by the `fuzz` preset (clang-15, ICEDEM_FUZZ=ON).
# Each target's seed corpus is fuzz/corpus/<target>/, its findings are kept as regression inputs
# in fuzz/regressions/<target>/, and the scenario target has a dictionary of the schema's keys and
# units (fuzz/scenario.dict).
set(ICEDEM_FUZZ_TARGETS scenario stl records checkpoint reference)
set(fuzz_options -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024)
foreach(target ${ICEDEM_FUZZ_TARGETS})
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE icedem_core icedem_warnings)
  target_compile_definitions(fuzz_${target} PRIVATE ICEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
  endif()
  # every seed and every kept finding once (a regression test of the findings)
  add_test(NAME fuzz.${target}_corpus
           COMMAND fuzz_${target} ${fuzz_options} -runs=0 ${dirs})
  # a minute of fuzzing from the corpus; new inputs go to a scratch folder of the build
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${target})
  add_test(NAME fuzz.${target}_minute
           COMMAND sh -c "mkdir -p \"$1\" && shift && exec \"$@\""
                   sh ${scratch} $<TARGET_FILE:fuzz_${target}> ${fuzz_options} ${dict}
                   -max_total_time=60 -print_final_stats=1 ${scratch} ${dirs})
  set_tests_properties(fuzz.${target}_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
  set_tests_properties(fuzz.${target}_minute PROPERTIES LABELS fuzz_minute TIMEOUT 300)
endforeach()
