# libFuzzer targets for the two readers of untrusted text: the scene loader and the
# extended-XYZ reader.  Only with clang (MAGBEADS_FUZZ=ON); fuzz/run.sh configures a
# build of its own and runs each target for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MAGBEADS_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# magbeads_fuzz(NAME source): a libFuzzer binary linked against the instrumented library.
function(magbeads_fuzz name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE magbeads_sim magbeads_flags)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

magbeads_fuzz(scene_fuzz scene_fuzz.cpp)
magbeads_fuzz(xyz_fuzz xyz_fuzz.cpp)
