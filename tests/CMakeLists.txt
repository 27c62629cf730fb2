find_package(GTest REQUIRED)
include(GoogleTest)

# magbeads_test(NAME LABEL source...): one GoogleTest binary, its tests registered with CTest
# under the tier label (unit | regression | validation | render; "long" marks runs CI skips).
function(magbeads_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE magbeads_sim magbeads_flags GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # "tests/<name>.hpp"
  target_compile_definitions(${name} PRIVATE
    MAGBEADS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MAGBEADS_BINARY="$<TARGET_FILE:magbeads>")
  add_dependencies(${name} magbeads)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

magbeads_test(units_test unit units_test.cpp)
magbeads_test(scene_test unit scene_test.cpp)
magbeads_test(snapshot_test unit snapshot_test.cpp)

if(MAGBEADS_RENDER)
  add_subdirectory(render)
endif()
magbeads_test(cli_test regression cli_test.cpp)
magbeads_test(sweep_test regression sweep_test.cpp)
if(MAGBEADS_MPI)
  target_compile_definitions(sweep_test PRIVATE MAGBEADS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  target_compile_definitions(sweep_test PRIVATE MAGBEADS_MPIEXEC="")
endif()
if(MAGBEADS_RENDER)
  target_compile_definitions(cli_test PRIVATE MAGBEADS_HAVE_RENDER_TESTS=1)
  target_link_libraries(cli_test PRIVATE magbeads_render)  # read_png for the pictures it checks
endif()

# Physics suite: closed forms (unit), hashes (regression), longer physics checks (validation).
magbeads_test(dipole_test unit dipole_test.cpp)
magbeads_test(tail_test unit tail_test.cpp)
magbeads_test(contact_test unit contact_test.cpp)
magbeads_test(wall_test unit wall_test.cpp)
magbeads_test(readings_test unit readings_test.cpp)
magbeads_test(neighbour_test unit neighbour_test.cpp)
magbeads_test(init_test unit init_test.cpp)
magbeads_test(determinism_test regression determinism_test.cpp)
magbeads_test(energy_test validation energy_test.cpp)
magbeads_test(cluster_test unit cluster_test.cpp)
magbeads_test(observables_test unit observables_test.cpp)
magbeads_test(mts_test unit mts_test.cpp)
magbeads_test(world_test unit world_test.cpp)
magbeads_test(sort_test unit sort_test.cpp)
magbeads_test(kick_test unit kick_test.cpp)
magbeads_test(analysis_test unit analysis_test.cpp)
magbeads_test(analysis_buckled_test unit analysis_buckled_test.cpp)
magbeads_test(checkpoint_test unit checkpoint_test.cpp)
magbeads_test(stability_test unit stability_test.cpp)
# The stability matrix (docs/stability.md): stiff and extreme cases, refused or run briefly.
magbeads_test(stability_matrix_test validation stability_matrix_test.cpp)
# Prints the matrix as docs/stability.md's table (not a test).
add_executable(stability_table stability_table.cpp)
target_link_libraries(stability_table PRIVATE magbeads_sim magbeads_flags)
magbeads_test(run_analysis_test unit run_analysis_test.cpp)
magbeads_test(height_sweep_test validation height_sweep_test.cpp)

# Pinned outputs (regression tier): the SHA-256 of observables.csv and final.xyz of the small
# scenes in tests/data/pinned, per instruction set of the pair kernels (MAGBEADS_PIN_ISA:
# avx512 for AVX-512 F/VL/DQ, portable for the x86-64 baseline build without -march=native;
# other sets have no pinned hashes and are skipped), each run on 1 and 2 threads against the
# same hashes.  Release builds only: another optimisation level or a sanitizer may round
# differently.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT MAGBEADS_SANITIZE AND NOT MAGBEADS_FUZZ)
  foreach(scene walls_b0 walls_ramp periodic_b300 paper_numerics)
    foreach(threads 1 2)
      add_test(NAME pinned.${scene}.threads${threads}
               COMMAND ${CMAKE_COMMAND}
                 -DBIN=$<TARGET_FILE:magbeads>
                 -DSCENE=${PROJECT_SOURCE_DIR}/tests/data/pinned/${scene}.yaml
                 -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/pinned/${scene}.t${threads}
                 -DEXPECTED=${PROJECT_SOURCE_DIR}/tests/data/pinned/${MAGBEADS_PIN_ISA}/${scene}.sha256
                 -DTHREADS=${threads}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/pinned_run.cmake)
      set_tests_properties(pinned.${scene}.threads${threads} PROPERTIES
        LABELS regression SKIP_REGULAR_EXPRESSION "MAGBEADS_PIN_SKIPPED")
    endforeach()
  endforeach()
endif()
