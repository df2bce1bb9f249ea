# The fuzz target's regression inputs, replayed by a plain build of the
# target (run_fuzzer.sh builds the libFuzzer one with clang).
add_executable(pbvr-fuzz-replay pbvr_fuzz.c)
target_compile_definitions(pbvr-fuzz-replay PRIVATE PBVR_FUZZ_REPLAY)
target_link_libraries(pbvr-fuzz-replay PRIVATE pbvr_core m)
file(GLOB PBVR_FUZZ_REGRESSIONS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*)
add_test(NAME fuzz.regressions COMMAND pbvr-fuzz-replay ${PBVR_FUZZ_REGRESSIONS})
set_tests_properties(fuzz.regressions PROPERTIES LABELS core)
