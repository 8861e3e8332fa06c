# Unit tests (GoogleTest), deck tests and regression tests (Python driving lmp).
find_package(GTest REQUIRED)

add_executable(test_core unit/test_hard_collision.cpp unit/test_restitution_table.cpp
  unit/test_contact_solver.cpp unit/test_agglomerate_core.cpp unit/test_binder_separation.cpp
  unit/test_binder_network.cpp unit/test_bridge_network.cpp
  unit/test_affine_skin.cpp unit/test_fragments.cpp unit/test_warm_start.cpp
  unit/test_contact_weights.cpp unit/test_ghost_owners.cpp
  unit/test_stamp_marks.cpp unit/test_size_neighbors.cpp)
target_link_libraries(test_core PRIVATE wetagg_core GTest::gtest_main)
target_compile_definitions(test_core PRIVATE WETAGG_POTENTIALS_DIR="${CMAKE_SOURCE_DIR}/potentials"
  WETAGG_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/unit/data")
gtest_discover_tests(test_core PROPERTIES LABELS unit)

set(LAMMPS_EXECUTABLE "" CACHE FILEPATH "lmp executable of the LAMMPS the plugin is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(NOT LAMMPS_EXECUTABLE OR NOT EXISTS "${LAMMPS_EXECUTABLE}")
  message(FATAL_ERROR "Tests need -DLAMMPS_EXECUTABLE=/path/to/lmp (got '${LAMMPS_EXECUTABLE}'); "
    "configure with -DBUILD_TESTING=OFF to build the plugin alone")
endif()
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)

# a copy of the plugin that claims to be built for another LAMMPS: the load must refuse it
list(TRANSFORM WETAGG_STYLE_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/ OUTPUT_VARIABLE _styles)
add_library(wetaggplugin_wrongversion MODULE ${CMAKE_SOURCE_DIR}/src/wetaggplugin.cpp ${_styles})
target_link_libraries(wetaggplugin_wrongversion PRIVATE wetagg_core lammps_headers)
target_compile_definitions(wetaggplugin_wrongversion PRIVATE WETAGG_PLUGIN_BUILT_FOR=20000101)
set_target_properties(wetaggplugin_wrongversion PROPERTIES PREFIX "" SUFFIX ".so")

set(WETAGG_TEST_ENV
  WETAGG_WRONG_PLUGIN=$<TARGET_FILE:wetaggplugin_wrongversion>
  WETAGG_LMP=${LAMMPS_EXECUTABLE}
  WETAGG_PLUGIN=$<TARGET_FILE:wetaggplugin>
  WETAGG_MPIRUN=${MPIEXEC_EXECUTABLE}
  WETAGG_SOURCE=${CMAKE_SOURCE_DIR}
  WETAGG_LAMMPS_VERSION=${WETAGG_LAMMPS_VERSION}
  LAMMPS_POTENTIALS=${CMAKE_SOURCE_DIR}/potentials
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
if(WETAGG_SANITIZE)
  # lmp itself is not sanitized: the runtimes must be loaded first for the plugin to use
  # them. LAMMPS and MPI leak by design at exit, so leaks are not reported; any other
  # finding ends the run with a non-zero exit, which fails the test.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE _ubsan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND WETAGG_TEST_ENV "LD_PRELOAD=${_asan}:${_ubsan}"
       "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
       "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# each Python test file is one ctest test; WORKING_DIRECTORY keeps outputs in the build
# (arguments after the timeout go to the script)
function(wetagg_python_test name script label timeout)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${WETAGG_TEST_ENV}" LABELS ${label}
                       TIMEOUT ${timeout})
endfunction()

wetagg_python_test(deck_load deck/test_load.py deck 120)
wetagg_python_test(deck_bad_inputs deck/test_bad_inputs.py deck 300)
wetagg_python_test(deck_batch_errors deck/test_batch_errors.py deck 300)
wetagg_python_test(deck_conservation deck/test_conservation.py deck 300)
wetagg_python_test(deck_newton_mpi deck/test_newton_mpi.py deck 600)
wetagg_python_test(deck_restart deck/test_restart.py deck 300)
wetagg_python_test(deck_restart_styles deck/test_restart_styles.py deck 900)
wetagg_python_test(deck_setpoint deck/test_setpoint.py deck 600)
wetagg_python_test(deck_agglomerate_fixes deck/test_agglomerate_fixes.py deck 600)
wetagg_python_test(deck_recenter_flow deck/test_recenter_flow.py deck 600)
wetagg_python_test(deck_bridges deck/test_bridges.py deck 300)
wetagg_python_test(deck_bridge_kick deck/test_bridge_kick.py deck 900)
wetagg_python_test(deck_agglomerate_load deck/test_agglomerate_load.py deck 600)
wetagg_python_test(deck_fragments deck/test_fragments.py deck 300)
wetagg_python_test(deck_neighbor_shear deck/test_neighbor_shear.py deck 600)
wetagg_python_test(deck_own_neighbors deck/test_own_neighbors.py deck 600)
wetagg_python_test(deck_chains deck/test_chains.py deck 300)
wetagg_python_test(deck_rank_invariance deck/test_rank_invariance.py deck 1800)
wetagg_python_test(deck_reproducible deck/test_reproducible.py deck 900)
wetagg_python_test(deck_numerical_faults deck/test_numerical_faults.py deck 300)
wetagg_python_test(deck_seam_dt_change deck/test_seam_dt_change.py deck 300)
wetagg_python_test(deck_seam_run_end deck/test_seam_run_end.py deck 300)
wetagg_python_test(deck_restart_formats deck/test_restart_formats.py deck 300)
wetagg_python_test(tools_bootstrap_fallback tools/test_bootstrap_fallback.py tools 300)
wetagg_python_test(tools_sweep tools/test_sweep.py tools 600)
wetagg_python_test(tools_breakage tools/test_breakage.py tools 600)
wetagg_python_test(tools_transition tools/test_transition.py tools 60)
wetagg_python_test(tools_overlap_depth tools/test_overlap_depth.py tools 60)
# the pair search's benchmark runs, and its list is every pair of its configurations
wetagg_python_test(tools_bench_neighbor_build tools/test_bench_neighbor_build.py tools 120
                   $<TARGET_FILE:bench_neighbor_build>)
wetagg_python_test(regression_table1 regression/table1.py regression 2400)
wetagg_python_test(regression_agglomerate regression/agglomerate.py regression 2400)
wetagg_python_test(regression_bridges_f regression/bridges_f.py regression 2400)
# issue 8's criterion with pair_style hard/overlap reach 0.3, reported (as above); asserted:
# every run reaches the strain and deforms. Three seeds resolve it only marginally: session 17's
# trajectories missed it on the newest LAMMPS at strain 10 (5.3 combined standard errors) and
# met it with 8 seeds, whose paired differences were all positive there (doc/validation.md)
wetagg_python_test(regression_bridges_f_reach regression/bridges_f.py regression 2400 --var reach 0.3)
