cmake_minimum_required(VERSION 3.22)
project(r3dm_edit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(R3DM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(R3DM_FUZZ "Build libFuzzer targets (needs clang)" OFF)

# Every dependency is a Debian package; see docs/dependencies.md for why each is here.
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB osgUtil)
find_package(tinyxml2 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(PROJ REQUIRED CONFIG)
find_package(GDAL REQUIRED)
find_package(GEOS 3.8 REQUIRED CONFIG)
find_package(meshoptimizer REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

set(R3DM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wno-missing-field-initializers -Werror)
# GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND R3DM_WARNINGS -Wno-restrict)
endif()

if(R3DM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The core library: compiler (manifest front end) and runtime (dataset, kernels, synth).
file(GLOB_RECURSE R3DM_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/runtime/*.cc ${CMAKE_SOURCE_DIR}/compiler/*.cc)
list(FILTER R3DM_CORE_SOURCES EXCLUDE REGEX "_test\\.cc$|_fuzz\\.cc$")
add_library(r3dm_core STATIC ${R3DM_CORE_SOURCES} ${CMAKE_BINARY_DIR}/version.cc)
configure_file(${CMAKE_SOURCE_DIR}/runtime/version.cc.in ${CMAKE_BINARY_DIR}/version.cc @ONLY)
target_include_directories(r3dm_core PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(r3dm_core SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(r3dm_core PUBLIC
  ${OPENSCENEGRAPH_LIBRARIES} tinyxml2::tinyxml2 tomlplusplus::tomlplusplus Eigen3::Eigen
  nanoflann::nanoflann PROJ::proj GDAL::GDAL GEOS::geos_c meshoptimizer::meshoptimizer TinyGLTF::TinyGLTF Threads::Threads)
target_compile_options(r3dm_core PRIVATE ${R3DM_WARNINGS})

file(GLOB R3DM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.cc)
add_executable(r3dm-edit ${R3DM_CLI_SOURCES})
target_link_libraries(r3dm-edit PRIVATE r3dm_core CLI11::CLI11)
target_compile_options(r3dm-edit PRIVATE ${R3DM_WARNINGS})

include(cmake/install.cmake)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
