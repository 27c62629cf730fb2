# Render tier: frame building (no GL), pixels from both GL backends, golden images, PNG and
# MP4 output, filming, panels.  All run headless (llvmpipe through OSMesa and EGL).
#
# Golden images live in tests/data/golden/.  To regenerate them after an intended change:
#   MAGBEADS_UPDATE_GOLDEN=1 ctest -L render -R Golden
# and look at the new PNGs before committing them.

magbeads_test(render_frame_test render frame_test.cpp)
target_link_libraries(render_frame_test PRIVATE magbeads_render)

magbeads_test(render_image_test render image_test.cpp)
target_link_libraries(render_image_test PRIVATE magbeads_render)

if(NOT MAGBEADS_SANITIZE)
  magbeads_test(render_renderer_test render renderer_test.cpp golden_test.cpp)
else()
  # Under LeakSanitizer, a process whose only GL context is EGL reports ~112 bytes "leaked"
  # from Mesa's swrast_dri.so, which eglTerminate dlcloses: LSan can no longer scan the
  # unloaded driver's globals (the roots) nor name it in the stack, so no suppression can
  # match.  Those tests run with leak checking off; every other test keeps it.
  add_executable(render_renderer_test renderer_test.cpp golden_test.cpp)
  target_link_libraries(render_renderer_test PRIVATE magbeads_sim magbeads_flags GTest::gtest_main)
  target_include_directories(render_renderer_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(render_renderer_test PRIVATE
    MAGBEADS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MAGBEADS_BINARY="$<TARGET_FILE:magbeads>")
  add_dependencies(render_renderer_test magbeads)
  gtest_discover_tests(render_renderer_test TEST_FILTER "-*/egl" DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS render)
  gtest_discover_tests(render_renderer_test TEST_FILTER "*/egl" DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS render ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
endif()
target_link_libraries(render_renderer_test PRIVATE magbeads_render)

magbeads_test(render_video_test render video_test.cpp filmer_test.cpp)
target_link_libraries(render_video_test PRIVATE magbeads_render PkgConfig::MAGBEADS_AV)

magbeads_test(render_panel_test render panel_test.cpp)
target_link_libraries(render_panel_test PRIVATE magbeads_render)

magbeads_test(render_layout_test render layout_test.cpp)
target_link_libraries(render_layout_test PRIVATE magbeads_render)

magbeads_test(render_film_test render film_test.cpp)
target_link_libraries(render_film_test PRIVATE magbeads_render PkgConfig::MAGBEADS_AV)
