# Unit tests live beside their code (x_test.cc); integration tests and fixtures live here.
file(GLOB_RECURSE R3DM_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/runtime/*_test.cc ${CMAKE_SOURCE_DIR}/compiler/*_test.cc ${CMAKE_SOURCE_DIR}/tests/*_test.cc)
list(APPEND R3DM_TEST_SOURCES ${CMAKE_SOURCE_DIR}/tests/test_util.cc ${CMAKE_SOURCE_DIR}/tests/sculpt_tool.cc)
add_executable(r3dm_tests ${R3DM_TEST_SOURCES})
target_link_libraries(r3dm_tests PRIVATE r3dm_core GTest::gtest GTest::gmock GTest::gtest_main)
target_compile_options(r3dm_tests PRIVATE ${R3DM_WARNINGS})
target_compile_definitions(r3dm_tests PRIVATE
  R3DM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  R3DM_BINARY_DIR="${CMAKE_BINARY_DIR}"
  R3DM_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
  R3DM_CLI="$<TARGET_FILE:r3dm-edit>")
add_dependencies(r3dm_tests r3dm-edit r3dm_completion)
include(GoogleTest)
gtest_discover_tests(r3dm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Fuzz targets: a deterministic smoke run in every test build; libFuzzer builds with R3DM_FUZZ.
# Sources compiled into a target itself get libFuzzer's coverage instrumentation.
set(R3DM_FUZZ_SOURCES_obj_check ${CMAKE_SOURCE_DIR}/runtime/obj_check.cc ${CMAKE_SOURCE_DIR}/runtime/input_file.cc)
set(R3DM_FUZZ_SOURCES_json ${CMAKE_SOURCE_DIR}/runtime/json_read.cc)
set(R3DM_FUZZ_SOURCES_ply_check ${CMAKE_SOURCE_DIR}/runtime/ply_check.cc)
set(R3DM_FUZZ_SOURCES_geojson ${CMAKE_SOURCE_DIR}/compiler/footprint.cc ${CMAKE_SOURCE_DIR}/compiler/ring_check.cc)
foreach(target toml xml wkt obj_check ply_check geojson json)
  if(R3DM_FUZZ)
    add_executable(${target}_fuzz ${CMAKE_SOURCE_DIR}/tests/fuzz/${target}_fuzz.cc ${R3DM_FUZZ_SOURCES_${target}})
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${target}_fuzz PRIVATE r3dm_core)
    set_target_properties(${target}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
  add_executable(${target}_fuzz_smoke ${CMAKE_SOURCE_DIR}/tests/fuzz/${target}_fuzz.cc ${CMAKE_SOURCE_DIR}/tests/fuzz/smoke_main.cc)
  target_link_libraries(${target}_fuzz_smoke PRIVATE r3dm_core)
  add_test(NAME fuzz_smoke_${target} COMMAND ${target}_fuzz_smoke ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/${target} 200)
endforeach()

# The glTF reader (runtime/gltf_io.h), fuzzed through GLB bytes in memory.
if(R3DM_FUZZ)
  add_executable(gltf_fuzz ${CMAKE_SOURCE_DIR}/tests/fuzz/gltf_fuzz.cc)
  target_compile_options(gltf_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(gltf_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(gltf_fuzz PRIVATE r3dm_core)
  set_target_properties(gltf_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endif()
add_executable(gltf_fuzz_smoke ${CMAKE_SOURCE_DIR}/tests/fuzz/gltf_fuzz.cc ${CMAKE_SOURCE_DIR}/tests/fuzz/smoke_main.cc)
target_link_libraries(gltf_fuzz_smoke PRIVATE r3dm_core)
add_test(NAME fuzz_smoke_gltf COMMAND gltf_fuzz_smoke ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/gltf 200)

# The tree is clang-format clean (./dev format fixes it).
find_program(R3DM_CLANG_FORMAT clang-format)
if(R3DM_CLANG_FORMAT)
  add_test(NAME format_check COMMAND ${CMAKE_SOURCE_DIR}/tests/format_check.sh ${CMAKE_SOURCE_DIR})
endif()
