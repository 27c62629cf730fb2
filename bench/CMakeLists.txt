# Benchmarks: they measure, they assert nothing.  Results go in notes and docs.
include_directories(${PROJECT_SOURCE_DIR})  # "bench/<name>.hpp"
add_executable(main_case_bench main_case.cpp)
target_link_libraries(main_case_bench PRIVATE magbeads_sim magbeads_flags)

# Error against run time of the accuracy knobs (docs/accuracy.md, bench/accuracy.sh).
add_executable(accuracy_bench accuracy.cpp)
target_link_libraries(accuracy_bench PRIVATE magbeads_sim magbeads_flags)

# Kernels on the main case (Google Benchmark, found by the top-level CMakeLists.txt).
add_executable(kernel_bench kernels.cpp)
target_link_libraries(kernel_bench PRIVATE magbeads_sim magbeads_flags benchmark::benchmark)

# The round trip between the two cores (the barriers' floor).
add_executable(core_latency core_latency.cpp)
find_package(Threads REQUIRED)
target_link_libraries(core_latency PRIVATE magbeads_flags Threads::Threads)

# Cost per bead-step from N = 2,000 to 100,000 at phi = 0.5 (bench/scaling.sh runs the sweep).
add_executable(scaling_bench scaling.cpp)
target_link_libraries(scaling_bench PRIVATE magbeads_sim magbeads_flags)

# Many small cells stepped in rounds: a large system's cost of its data's size alone.
add_executable(cells_bench cells.cpp)
target_link_libraries(cells_bench PRIVATE magbeads_sim magbeads_flags)

# One core's memory bandwidth for structure-of-arrays passes (read against the large systems'
# cost per bead-step, docs/benchmarks.md).
add_executable(memory_bandwidth memory_bandwidth.cpp)
target_link_libraries(memory_bandwidth PRIVATE magbeads_flags)
target_compile_options(memory_bandwidth PRIVATE -fopenmp-simd)  # its one `omp simd` loop, no runtime
