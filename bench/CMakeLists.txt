# Benchmarks: built with the project, run by hand (CONTRIBUTING.md); they print ratios.
function(r3dm_bench name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE r3dm_core ${ARGN})
  target_compile_options(${name} PRIVATE ${R3DM_WARNINGS})
endfunction()

foreach(b plan_scale_bench incremental_bench ring_bench validate_scale_bench shard_plan_bench
          city_bench)
  r3dm_bench(${b})
endforeach()
r3dm_bench(propagation_bench)
target_compile_definitions(propagation_bench PRIVATE R3DM_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
r3dm_bench(model_bench)
target_compile_definitions(model_bench PRIVATE R3DM_BENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}" R3DM_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
find_package(OpenSceneGraph 3.6 COMPONENTS osgViewer)
if(OSGVIEWER_FOUND)
  r3dm_bench(render_bench ${OSGVIEWER_LIBRARIES})
endif()
