cmake_minimum_required(VERSION 3.25)
project(ihmbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(IHM_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(IHM_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(IHM_USE_CCACHE "Compile through ccache when it is installed" ON)
option(IHM_BUILD_FUZZ "Build the libFuzzer targets (needs clang; see the fuzz preset)" OFF)

if(IHM_USE_CCACHE)
  find_program(IHM_CCACHE ccache)
  if(IHM_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${IHM_CCACHE})
  endif()
endif()

# Warnings for our targets only (third-party headers are included as SYSTEM by their imported targets).
add_library(ihm_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s string concatenation (GCC PR 105329).
target_compile_options(ihm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
# On in the release preset (the one CI builds): a warning is fixed when it appears, not collected.
option(IHM_WARNINGS_AS_ERRORS "Treat the project's compiler warnings as errors" OFF)
if(IHM_WARNINGS_AS_ERRORS)
  target_compile_options(ihm_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)

# The repository root, used by the CLI to find shipped data when run from elsewhere.
set(IHM_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(scoring)
add_subdirectory(rules)
add_subdirectory(fixtures)
add_subdirectory(sim)
add_subdirectory(planning)
add_subdirectory(strategies)
add_subdirectory(render)
add_subdirectory(view)
add_subdirectory(trial)
add_subdirectory(sweep)
add_subdirectory(apps)

if(IHM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(cmake/IhmTest.cmake)
  add_subdirectory(tests)
endif()

if(IHM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(IHM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
