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

magbeads_test(render_renderer_test render renderer_test.cpp golden_test.cpp)
target_link_libraries(render_renderer_test PRIVATE magbeads_render)

magbeads_test(render_video_test render video_test.cpp filmer_test.cpp)
target_link_libraries(render_video_test PRIVATE magbeads_render PkgConfig::MAGBEADS_AV)

magbeads_test(render_panel_test render panel_test.cpp)
target_link_libraries(render_panel_test PRIVATE magbeads_render)
