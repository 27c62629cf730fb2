# Benchmarks: they measure, they assert nothing.  Results go in notes and docs.
add_executable(main_case_bench main_case.cpp)
target_link_libraries(main_case_bench PRIVATE magbeads_sim magbeads_flags)

# Error against run time of the accuracy knobs (docs/accuracy.md, bench/accuracy.sh).
add_executable(accuracy_bench accuracy.cpp)
target_link_libraries(accuracy_bench PRIVATE magbeads_sim magbeads_flags)
