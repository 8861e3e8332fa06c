# WETAGG: LAMMPS plugin package for wet agglomerates in granular shear flows.
#
#   cmake -S . -B build -DLAMMPS_SOURCE_DIR=/path/to/lammps [-DLAMMPS_BINARY_DIR=/path/to/lammps/build]
#   cmake --build build
#
# LAMMPS_SOURCE_DIR: the LAMMPS source tree the plugin will be loaded into (its top or its
# src/ folder). LAMMPS_BINARY_DIR (optional): that LAMMPS's CMake build folder, from whose
# cache MPI, integer sizes and exceptions are taken so the plugin matches it exactly.
cmake_minimum_required(VERSION 3.16)
project(wetagg VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not allowed: use cmake -S . -B build")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

include(LAMMPSTree)        # LAMMPS_HEADER_DIR, WETAGG_LAMMPS_VERSION, target lammps_headers
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# AddressSanitizer + UndefinedBehaviorSanitizer for the package's own code (core, plugin,
# unit tests); tools/run_sanitized.sh builds and tests with it. The deck tests then run
# the unsanitized lmp with the sanitizer runtimes preloaded (tests/CMakeLists.txt).
option(WETAGG_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(WETAGG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# physics without LAMMPS types, unit-tested alone
add_library(wetagg_core STATIC
  src/core/hard_collision.cpp
  src/core/contact_solver.cpp
  src/core/rigid_frame.cpp
  src/core/shape.cpp
  src/core/fragments.cpp
  src/core/restitution_table.cpp
  src/core/bridge_network.cpp
  src/core/affine_skin.cpp
  src/core/ghost_owners.cpp
  src/core/size_neighbors.cpp)
target_include_directories(wetagg_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(wetagg_core PUBLIC Eigen3::Eigen)
target_compile_options(wetagg_core PRIVATE -Wall -Wextra)

# the plugin: one loader registering every style
set(WETAGG_STYLE_SOURCES src/pair_hard_overlap.cpp src/fix_hard_overlap_stats.cpp src/fix_flip_guard.cpp
  src/fix_binder_stokes.cpp src/fix_binder_bridges.cpp src/fix_recenter_shear.cpp src/compute_agglomerate.cpp src/compute_fragments.cpp src/wetagg_info.cpp
  src/fix_neighbor_shear.cpp src/fault_watch.cpp src/binder_capture.cpp src/ghost_exchange.cpp)
add_library(wetaggplugin MODULE
  src/wetaggplugin.cpp ${WETAGG_STYLE_SOURCES})
target_compile_definitions(wetaggplugin PRIVATE WETAGG_VERSION="${PROJECT_VERSION}")
target_link_libraries(wetaggplugin PRIVATE wetagg_core lammps_headers)
target_compile_options(wetaggplugin PRIVATE -Wall)
set_target_properties(wetaggplugin PROPERTIES PREFIX "" SUFFIX ".so")

include(CTest)
if(BUILD_TESTING)
  # the per-step pair search alone, timed (a benchmark: examples/bench/bench_neighbor_build.cpp)
  add_executable(bench_neighbor_build examples/bench/bench_neighbor_build.cpp)
  target_link_libraries(bench_neighbor_build PRIVATE wetagg_core)
  target_compile_options(bench_neighbor_build PRIVATE -Wall -Wextra)
  add_subdirectory(tests)
endif()
