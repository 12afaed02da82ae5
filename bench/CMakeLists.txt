# Benchmarks: built with the project, run by hand (CONTRIBUTING.md); they print ratios.
add_executable(plan_scale_bench plan_scale_bench.cc)
target_link_libraries(plan_scale_bench PRIVATE r3dm_core)
target_compile_options(plan_scale_bench PRIVATE ${R3DM_WARNINGS})
add_executable(propagation_bench propagation_bench.cc)
target_link_libraries(propagation_bench PRIVATE r3dm_core)
target_compile_options(propagation_bench PRIVATE ${R3DM_WARNINGS})
target_compile_definitions(propagation_bench PRIVATE R3DM_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
