# The simulation library: the paper's model, scenes, snapshots.  Public headers are
# included as "sim/<name>.hpp" from the project root.
add_library(magbeads_sim
  params.cpp
  units.cpp
  scene.cpp
  snapshot.cpp
  state.cpp
  init.cpp
  neighbour.cpp
  cluster.cpp
  tail.cpp
  near.cpp
  forces.cpp
  world.cpp
  observables.cpp
  run.cpp
  checkpoint.cpp
  analysis.cpp
  sweep.cpp
  stability.cpp
  run_analysis.cpp
)
target_include_directories(magbeads_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(magbeads_sim PUBLIC Eigen3::Eigen PRIVATE yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB magbeads_flags)
if(MAGBEADS_OPENMP)
  target_link_libraries(magbeads_sim PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(magbeads_sim PUBLIC MAGBEADS_HAVE_OPENMP=1)
endif()
# GCC 12 warns inside its own AVX-512 gather intrinsics (a known false positive).
set_source_files_properties(forces.cpp cluster.cpp near.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
