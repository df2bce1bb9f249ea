add_subdirectory(Synthetic)
add_subdirectory(Reference)
add_subdirectory(Core)
add_subdirectory(Benchmark)
