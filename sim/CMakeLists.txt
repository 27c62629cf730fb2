# The simulation library, in layers.  Each folder is its own target and may include only
# its own headers and those of the layers it links:
#
#   model     Params (the paper's model and the run's settings), State, Diagnostic, Eq. 10-11
#   physics   force laws, contact and pair lists, the team of threads, World::step()   -> model
#   io        snapshots, checkpoints, units, the scene loader and validator             -> physics
#   init      initial states                                                           -> io
#   analysis  structural analysis of snapshots, observables of a World                 -> io
#   run       a whole run into an output folder, the run's analysis window, sweeps     -> init, analysis
#
# Headers are included as "sim/<layer>/<name>.hpp".  The include path of a target holds only
# its own layer and, through linking, the layers below it: each layer's folder is reached
# through a link under ${CMAKE_BINARY_DIR}/layers/<layer>/sim/, not through the source root,
# so an include that points up the stack ("sim/run/run.hpp" from physics) is a build error,
# "No such file or directory".  magbeads_sim links every layer for the command, the tests and
# the benchmarks.

# magbeads_layer(NAME SOURCES file... [LINK dep...] [PRIVATE_LINK dep...]): the target
# magbeads_NAME of sim/NAME/, linking LINK publicly (its headers use them) and PRIVATE_LINK privately.
function(magbeads_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LINK;PRIVATE_LINK")
  set(root ${CMAKE_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${root}/sim)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${name} ${root}/sim/${name} SYMBOLIC)
  add_library(magbeads_${name} STATIC ${arg_SOURCES})
  target_include_directories(magbeads_${name} PUBLIC $<BUILD_INTERFACE:${root}>)
  target_link_libraries(magbeads_${name} PUBLIC ${arg_LINK} PRIVATE magbeads_flags ${arg_PRIVATE_LINK})
endfunction()

magbeads_layer(model
  SOURCES model/params.cpp model/state.cpp model/diagnostic.cpp model/idealized.cpp)
magbeads_layer(physics
  SOURCES physics/neighbour.cpp physics/cluster.cpp physics/tail.cpp physics/near.cpp
          physics/forces.cpp physics/world.cpp physics/stability.cpp
  LINK magbeads_model)
magbeads_layer(io
  SOURCES io/units.cpp io/scene.cpp io/scene_keys.cpp io/scene_yaml.cpp io/scene_assign.cpp
          io/scene_values.cpp io/scene_check.cpp io/scene_text.cpp io/scene_write.cpp
          io/scene_sweep.cpp io/scene_panel.cpp io/snapshot.cpp io/checkpoint.cpp io/file_io.cpp io/vtk.cpp
  LINK magbeads_physics
  PRIVATE_LINK yaml-cpp ZLIB::ZLIB)
magbeads_layer(init
  SOURCES init/init.cpp
  LINK magbeads_io)
magbeads_layer(analysis
  SOURCES analysis/analysis.cpp analysis/observables.cpp analysis/contact_network.cpp
  LINK magbeads_io)
magbeads_layer(run
  SOURCES run/run.cpp run/run_analysis.cpp run/sweep.cpp run/folder_lock.cpp run/vtk_output.cpp
  LINK magbeads_init magbeads_analysis
  PRIVATE_LINK Eigen3::Eigen nlohmann_json::nlohmann_json)

if(MAGBEADS_OPENMP)
  target_link_libraries(magbeads_physics PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(magbeads_physics PUBLIC MAGBEADS_HAVE_OPENMP=1)
endif()
# GCC 12 warns inside its own AVX-512 gather and reduction intrinsics (known false positives:
# the headers' deliberately undefined registers, GCC PR 105593), and about the
# register types' may_alias attribute, which a template argument drops: the laws take lanes
# by value (physics/lanes.hpp), never through a pointer, so nothing aliases through them.
set_source_files_properties(physics/forces.cpp physics/cluster.cpp physics/near.cpp
                            PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized;-Wno-ignored-attributes")

add_library(magbeads_sim INTERFACE)
target_link_libraries(magbeads_sim INTERFACE magbeads_run)
