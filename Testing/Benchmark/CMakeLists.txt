# pbvr-bench: a program, not a test. Reads .vtu files through VTK where
# ParaView is present.
add_executable(pbvr-bench pbvr_bench.c pbvr_tf_json.c)
target_link_libraries(pbvr-bench PRIVATE pbvr_core pbvr_synthetic)
if(ParaView_FOUND)
  add_library(pbvr_bench_input STATIC pbvr_bench_input.cxx)
  target_link_libraries(pbvr_bench_input PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy)
  target_compile_definitions(pbvr-bench PRIVATE PBVR_BENCH_HAVE_VTK)
  target_link_libraries(pbvr-bench PRIVATE pbvr_bench_input)
  set_target_properties(pbvr-bench PROPERTIES LINKER_LANGUAGE CXX)
endif()
