include(GoogleTest)
set(MT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared reference data")

mt_add_test(core_test SOURCES engine/core/camera_test.cc engine/core/error_test.cc engine/core/plane_fit_test.cc DEPS mt_core)
mt_add_test(io_test
  SOURCES engine/io/box_file_test.cc engine/io/clicks_file_test.cc engine/io/calibration_file_test.cc
          engine/io/csv_test.cc engine/io/session_test.cc engine/io/source_test.cc engine/io/atomic_file_test.cc engine/io/json_cursor_test.cc
          engine/io/tuio_test.cc
  DEPS mt_io)
mt_add_test(sim_test
  SOURCES engine/sim/rig_test.cc engine/sim/ray_scene_test.cc engine/sim/renderer_test.cc
          engine/sim/session_writer_test.cc engine/sim/box_clicks_test.cc engine/sim/depth_hand_test.cc
          engine/sim/scene_test.cc engine/sim/sim_source_test.cc engine/stereo/triangulate_test.cc
          engine/stereo/correspondence_test.cc
  DEPS mt_sim mt_stereo)
mt_add_test(cli_test SOURCES app/cli_test.cc DEPS mt_io mt_sim mt_mirror)
target_compile_definitions(cli_test PRIVATE MT_EXE="$<TARGET_FILE:mirrortrack>")
add_dependencies(cli_test mirrortrack)

if(MIRRORTRACK_GUI)
  mt_add_test(gui_test SOURCES app/snapshot_test.cc app/gui_window_test.cc app/hand_panel_test.cc app/gui_calibration_test.cc
    DEPS mt_gui mt_stereo)
  target_compile_definitions(gui_test PRIVATE MT_EXE="$<TARGET_FILE:mirrortrack>")
  add_dependencies(gui_test mirrortrack)
endif()

# Benchmarks: built with the tests, run by hand (see README), never asserted on.
find_package(benchmark REQUIRED)
add_executable(sim_bench bench/sim_bench.cc)
target_link_libraries(sim_bench PRIVATE mt_sim benchmark::benchmark)
mt_target_defaults(sim_bench)

mt_add_test(calib_test SOURCES engine/calib/tsai_model_test.cc engine/calib/tsai_test.cc engine/calib/opencv_export_test.cc DEPS mt_calib)
mt_add_test(rig_calib_test SOURCES engine/calib/rig_calibration_test.cc engine/calib/tsai_real_data_test.cc DEPS mt_calib mt_sim mt_stereo)
mt_add_test(mirror_test
  SOURCES engine/mirror/edge_lines_test.cc engine/mirror/reflection_pairs_test.cc engine/mirror/mirror_geometry_test.cc
          engine/mirror/detector_options_test.cc engine/mirror/fill_finger_test.cc
          engine/mirror/detector_session_test.cc engine/mirror/skin_gate_test.cc engine/mirror/detector_windows_test.cc
          engine/mirror/fast_image_test.cc engine/mirror/detection_score_test.cc
  DEPS mt_mirror mt_sim)
add_executable(detector_bench bench/detector_bench.cc)
target_link_libraries(detector_bench PRIVATE mt_mirror mt_sim benchmark::benchmark)
mt_target_defaults(detector_bench)
mt_add_test(hand_test SOURCES engine/hand/skin_model_test.cc engine/hand/hand_tracker_test.cc engine/hand/markers_test.cc
  DEPS mt_hand mt_sim)
add_executable(hand_bench bench/hand_bench.cc)
target_link_libraries(hand_bench PRIVATE mt_hand mt_sim benchmark::benchmark)
mt_target_defaults(hand_bench)
mt_add_test(pipeline_test SOURCES engine/pipeline/settings_test.cc engine/pipeline/train_test.cc engine/pipeline/mirror_pipeline_test.cc DEPS mt_pipeline mt_sim)
mt_add_test(track_test SOURCES engine/track/stack_test.cc engine/track/tracker_test.cc DEPS mt_track mt_sim)
