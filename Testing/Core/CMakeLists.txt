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
  test_hierarchy)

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
  test_hierarchy)

foreach(name IN LISTS pbvr_core_tests)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE pbvr_core pbvr_reference)
  if(name IN_LIST pbvr_synthetic_tests)
    target_link_libraries(${name} PRIVATE pbvr_synthetic)
  endif()
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wshadow -Wno-unused-function)
  endif()
  add_test(NAME core.${name} COMMAND ${name})
  set_tests_properties(core.${name} PROPERTIES TIMEOUT ${pbvr_core_timeout} LABELS core)
endforeach()

# The CPU splatting core of the particle mapper (Rendering/Core/pbvr_splat).
add_executable(test_splat test_splat.c)
target_link_libraries(test_splat PRIVATE pbvr_splat)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_splat PRIVATE -Wall -Wextra -Wshadow -Wno-unused-function)
endif()
add_test(NAME core.test_splat COMMAND test_splat)
set_tests_properties(core.test_splat PROPERTIES TIMEOUT ${pbvr_core_timeout} LABELS core)

# The noise left in a frame against the spread over independent frames.
add_executable(test_splat_noise test_splat_noise.c)
target_link_libraries(test_splat_noise PRIVATE pbvr_splat)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_splat_noise PRIVATE -Wall -Wextra -Wshadow -Wno-unused-function)
endif()
add_test(NAME core.test_splat_noise COMMAND test_splat_noise)
set_tests_properties(core.test_splat_noise PROPERTIES TIMEOUT ${pbvr_core_timeout} LABELS core)

# Per-pass depth compositing of several ranks' pass images (Rendering/Core/pbvr_composite).
add_executable(test_composite test_composite.c)
target_link_libraries(test_composite PRIVATE pbvr_splat)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_composite PRIVATE -Wall -Wextra -Wshadow -Wno-unused-function)
endif()
add_test(NAME core.test_composite COMMAND test_composite)
set_tests_properties(core.test_composite PROPERTIES TIMEOUT ${pbvr_core_timeout} LABELS core)
