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

magbeads_test(units_test unit io/units_test.cpp)
magbeads_test(scene_test unit io/scene_test.cpp)
magbeads_test(snapshot_test unit io/snapshot_test.cpp)

if(MAGBEADS_RENDER)
  add_subdirectory(render)
endif()
magbeads_test(cli_test regression app/cli_test.cpp)
magbeads_test(sweep_test regression app/sweep_test.cpp)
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
magbeads_test(dipole_test unit physics/dipole_test.cpp)
magbeads_test(tail_test unit physics/tail_test.cpp)
magbeads_test(contact_test unit physics/contact_test.cpp)
magbeads_test(wall_test unit physics/wall_test.cpp)
magbeads_test(readings_test unit physics/readings_test.cpp)
magbeads_test(neighbour_test unit physics/neighbour_test.cpp)
magbeads_test(init_test unit init/init_test.cpp)
magbeads_test(determinism_test regression physics/determinism_test.cpp)
magbeads_test(energy_test validation physics/energy_test.cpp)
magbeads_test(cluster_test unit physics/cluster_test.cpp)
magbeads_test(observables_test unit analysis/observables_test.cpp)
magbeads_test(mts_test unit physics/mts_test.cpp)
magbeads_test(world_test unit physics/world_test.cpp)
magbeads_test(sort_test unit physics/sort_test.cpp)
magbeads_test(kick_test unit physics/kick_test.cpp)
magbeads_test(analysis_test unit analysis/analysis_test.cpp)
magbeads_test(analysis_buckled_test unit analysis/analysis_buckled_test.cpp)
magbeads_test(checkpoint_test unit io/checkpoint_test.cpp)
magbeads_test(stability_test unit physics/stability_test.cpp)
# The stability matrix (docs/stability.md): stiff and extreme cases, refused or run briefly.
magbeads_test(stability_matrix_test validation physics/stability_matrix_test.cpp)
# Prints the matrix as docs/stability.md's table (not a test).
add_executable(stability_table physics/stability_table.cpp)
target_link_libraries(stability_table PRIVATE magbeads_sim magbeads_flags)
magbeads_test(run_analysis_test unit run/run_analysis_test.cpp)
# Output folders' locks and I/O faults (a file-size limit, missing folders) of the writers.
magbeads_test(folder_lock_test unit run/folder_lock_test.cpp)
magbeads_test(file_io_test unit io/file_io_test.cpp)
magbeads_test(vtk_test unit io/vtk_test.cpp)
target_link_libraries(vtk_test PRIVATE ZLIB::ZLIB)  # inflates the compressed arrays it checks
magbeads_test(contact_network_test unit analysis/contact_network_test.cpp)
magbeads_test(vtk_command_test regression app/vtk_command_test.cpp)

# A run's VTK series read back by VTK's own reader (python3-vtk9), and the ParaView example
# rendered headless (pvpython, and VTK alone), each skipped with a message where its tool is
# missing.  The Python is the first python3 that imports VTK (Debian's /usr/bin/python3 with
# python3-vtk9), else any python3, whose test then says it is skipped.
function(magbeads_python_has_vtk result candidate)
  execute_process(COMMAND ${candidate} -c "import vtkmodules.vtkIOXML" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    set(${result} FALSE PARENT_SCOPE)
  endif()
endfunction()
find_program(MAGBEADS_VTK_PYTHON NAMES python3 PATHS /usr/bin VALIDATOR magbeads_python_has_vtk)
find_program(MAGBEADS_PYTHON3 NAMES python3)
find_program(MAGBEADS_PVPYTHON NAMES pvpython)
set(_vtk_python ${MAGBEADS_VTK_PYTHON})
if(NOT _vtk_python)
  set(_vtk_python ${MAGBEADS_PYTHON3})
endif()
set(_pvpython "")
if(MAGBEADS_PVPYTHON)
  set(_pvpython ${MAGBEADS_PVPYTHON})
endif()
if(_vtk_python)
  set(_tiny ${PROJECT_SOURCE_DIR}/tests/data/scenes/tiny.yaml)
  add_test(NAME VtkSeries.ReadBackByVtk
           COMMAND ${_vtk_python} ${CMAKE_CURRENT_SOURCE_DIR}/run/vtk_series_test.py $<TARGET_FILE:magbeads> ${_tiny}
                   ${CMAKE_CURRENT_BINARY_DIR}/vtk_series)
  add_test(NAME ParaViewExample.RendersWithPvpython
           COMMAND ${_vtk_python} ${CMAKE_CURRENT_SOURCE_DIR}/run/paraview_example_test.py $<TARGET_FILE:magbeads>
                   ${_tiny} ${CMAKE_CURRENT_BINARY_DIR}/vtk_example_pvpython "${_pvpython}" paraview)
  add_test(NAME ParaViewExample.RendersWithVtk
           COMMAND ${_vtk_python} ${CMAKE_CURRENT_SOURCE_DIR}/run/paraview_example_test.py $<TARGET_FILE:magbeads>
                   ${_tiny} ${CMAKE_CURRENT_BINARY_DIR}/vtk_example_vtk ${_vtk_python} vtk)
  set_tests_properties(VtkSeries.ReadBackByVtk ParaViewExample.RendersWithPvpython ParaViewExample.RendersWithVtk
                       PROPERTIES LABELS regression SKIP_RETURN_CODE 77)
endif()
magbeads_test(height_sweep_test validation run/height_sweep_test.cpp)

# The layers' include paths (sim/CMakeLists.txt): a source of the physics layer builds with
# the model's headers, and one that includes the run layer's does not.  The probes build only
# when these tests run (one at a time: each runs the build tool on this tree).
foreach(way down up)
  add_library(layering_probe_${way} OBJECT EXCLUDE_FROM_ALL layering_probe.cpp)
  target_link_libraries(layering_probe_${way} PRIVATE magbeads_physics magbeads_flags)
endforeach()
target_compile_definitions(layering_probe_up PRIVATE MAGBEADS_PROBE_UP=1)
add_test(NAME Layering.IncludeOfALowerLayerBuilds
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_down)
add_test(NAME Layering.IncludeOfAHigherLayerFailsToBuild
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_up)
set_tests_properties(Layering.IncludeOfAHigherLayerFailsToBuild PROPERTIES
  PASS_REGULAR_EXPRESSION "sim/run/run.hpp: No such file or directory")
set_tests_properties(Layering.IncludeOfALowerLayerBuilds Layering.IncludeOfAHigherLayerFailsToBuild
  PROPERTIES LABELS unit RUN_SERIAL TRUE)

# The C++ sources follow .clang-format: clang-format --dry-run --Werror finds nothing to change.
# Only with Debian 12's clang-format 14 (debian-packages.txt): another version lays out some
# constructs differently.
find_program(MAGBEADS_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(MAGBEADS_CLANG_FORMAT)
  execute_process(COMMAND ${MAGBEADS_CLANG_FORMAT} --version OUTPUT_VARIABLE _clang_format_version)
  if(_clang_format_version MATCHES "version 14\\.")
    set(_formatted)
    foreach(dir sim render app tests bench fuzz examples)
      file(GLOB_RECURSE _files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp ${PROJECT_SOURCE_DIR}/${dir}/*.hpp)
      list(APPEND _formatted ${_files})
    endforeach()
    add_test(NAME Format.SourcesFollowClangFormat
             COMMAND ${MAGBEADS_CLANG_FORMAT} --dry-run --Werror --style=file ${_formatted})
    set_tests_properties(Format.SourcesFollowClangFormat PROPERTIES LABELS unit)
  endif()
endif()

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
