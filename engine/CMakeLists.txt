# The tracking engine: OpenCV + Eigen + the standard library only. No target
# here may link ImGui, GLFW or OpenGL.

mt_add_library(mt_core
  SOURCES core/error.cc core/camera.cc core/plane_fit.cc core/memory.cc
  DEPS opencv_core opencv_calib3d Eigen3::Eigen)

mt_add_library(mt_io
  SOURCES io/atomic_file.cc io/json_cursor.cc io/box_file.cc io/clicks_file.cc
          io/calibration_file.cc io/csv.cc io/session.cc io/source.cc io/recorder.cc
          io/settings_file.cc io/depth_camera.cc io/tuio.cc
  DEPS mt_core opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json Threads::Threads
  PCH <opencv2/core.hpp> <nlohmann/json.hpp> <string> <vector>)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
target_link_libraries(mt_io PRIVATE PkgConfig::LIBLO)
# Live depth cameras when Debian's libopenni2-dev is there (cmake/setup.sh installs it).
pkg_check_modules(OPENNI2 IMPORTED_TARGET libopenni2)
if(OPENNI2_FOUND)
  target_link_libraries(mt_io PRIVATE PkgConfig::OPENNI2)
  set_source_files_properties(io/depth_camera.cc PROPERTIES COMPILE_DEFINITIONS MT_WITH_OPENNI2)
  message(STATUS "OpenNI2 found: live depth cameras enabled")
endif()

mt_add_library(mt_sim
  SOURCES sim/rig.cc sim/scene.cc sim/ray_scene.cc sim/renderer.cc sim/session_writer.cc
          sim/box_clicks.cc sim/depth_hand.cc sim/sim_source.cc
  DEPS mt_io opencv_imgproc
  PCH <opencv2/core.hpp> <string> <vector>)

find_package(Ceres REQUIRED)
mt_add_library(mt_calib
  SOURCES calib/tsai_model.cc calib/tsai.cc calib/opencv_export.cc calib/opencv_refine.cc calib/covariance.cc calib/rig_calibration.cc
  DEPS mt_io Ceres::ceres opencv_calib3d)

mt_add_library(mt_stereo
  SOURCES stereo/triangulate.cc stereo/correspondence.cc
  DEPS mt_core)

mt_add_library(mt_mirror
  SOURCES mirror/detector_options.cc mirror/edge_lines.cc mirror/mirror_geometry.cc
          mirror/reflection_pairs.cc mirror/detector.cc mirror/detection_score.cc mirror/fast_image.cc
  DEPS mt_io opencv_imgproc)

mt_add_library(mt_hand
  SOURCES hand/skin_model.cc hand/hand_tracker.cc hand/markers.cc hand/tip_score.cc
  DEPS mt_io opencv_imgproc)

mt_add_library(mt_track
  SOURCES track/tracker.cc track/track_score.cc
  DEPS mt_stereo mt_io)

# The one place that wires stages together: settings for all of them.
mt_add_library(mt_pipeline
  SOURCES pipeline/settings.cc pipeline/mirror_pipeline.cc pipeline/train.cc
  DEPS mt_mirror mt_hand mt_track)
