# Small programs a user copies from; built by CMake so they cannot rot.
add_executable(two_layers two_layers.cpp)
target_link_libraries(two_layers PRIVATE magbeads_sim magbeads_flags)
