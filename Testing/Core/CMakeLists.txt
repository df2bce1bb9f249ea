# Tests of the sampling core: one C11 executable per topic, each asserting
# exact values or fixed-seed statistics with stated tolerances. Under the
# sanitizers (PBVR_SANITIZE) they run several times slower: a longer
# timeout there.
if(PBVR_SANITIZE)
  set(pbvr_core_timeout 300)
else()
  set(pbvr_core_timeout 60)
endif()
set(pbvr_core_tests
  test_density
  test_tet
  test_exact_quadrature
  test_layered_convergence
  test_exact_distribution
  test_layered_sampling
  test_layered_paper
  test_layered_independent
  test_threads
  test_pass_range
  test_previous_montecarlo
  test_degenerate
  test_culling
  test_sizing
  test_view
  test_smooth_normals
  test_carried
  test_hash
  test_index_update
  test_hierarchy
  test_region)

# Which tests need the synthetic meshes.
set(pbvr_synthetic_tests
  test_exact_distribution
  test_layered_sampling
  test_layered_paper
  test_layered_independent
  test_threads
  test_pass_range
  test_culling
  test_sizing
  test_smooth_normals
  test_carried
  test_index_update
  test_hierarchy
  test_region)

# The CPU splatting core of the particle mapper (Rendering/Core/pbvr_splat):
# the splat itself, the noise left in a frame against the spread over
# independent frames, the passes drawn for a part of a frame, and per-pass
# depth compositing of several ranks' pass images (pbvr_composite).
set(pbvr_splat_tests test_splat test_splat_noise test_splat_region test_composite)

foreach(name IN LISTS pbvr_core_tests pbvr_splat_tests)
  add_executable(${name} ${name}.c)
  if(name IN_LIST pbvr_splat_tests)
    target_link_libraries(${name} PRIVATE pbvr_splat)
  else()
    target_link_libraries(${name} PRIVATE pbvr_core pbvr_reference)
  endif()
  if(name IN_LIST pbvr_synthetic_tests)
    target_link_libraries(${name} PRIVATE pbvr_synthetic)
  endif()
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wshadow -Wno-unused-function)
  endif()
  add_test(NAME core.${name} COMMAND ${name})
  set_tests_properties(core.${name} PROPERTIES TIMEOUT ${pbvr_core_timeout} LABELS core)
endforeach()
