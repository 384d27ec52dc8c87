# The command line is built on the engine alone; the GUI parts join it when
# MIRRORTRACK_GUI is on.
mt_add_library(mt_cli
  SOURCES cli_common.cc cli_simulate.cc cli_calibrate.cc cli_record.cc cli_hand.cc cli_track.cc cli_bench.cc cli_train.cc
  DEPS mt_sim mt_calib mt_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json
  PCH <CLI/CLI.hpp> <nlohmann/json.hpp> <opencv2/core.hpp>)

add_executable(mirrortrack main.cc)
target_link_libraries(mirrortrack PRIVATE mt_cli)
mt_target_defaults(mirrortrack)

if(MIRRORTRACK_GUI)
  mt_add_library(mt_gui
    SOURCES gui/backend_glfw.cc gui/backend_osmesa.cc gui/osmesa_context.cc gui/frame_pump.cc gui/app_state.cc gui/status_panel.cc
            gui/water_surface.cc gui/hand_state.cc gui/hand_panel.cc gui/calib_state.cc gui/calibration_panel.cc
            gui/tuning_panel.cc gui/view3d_panel.cc
            gui/camera_panel.cc gui/display_map_panel.cc gui/layout.cc gui/gui_main.cc cli_gui.cc
    DEPS mt_cli mt_sim mt_hand mt_mirror mt_calib mt_pipeline mt_track mt_widgets PkgConfig::OSMESA glfw
    PCH <imgui.h> <opencv2/core.hpp> <string> <vector>)
  target_link_libraries(mirrortrack PRIVATE mt_gui)
  target_compile_definitions(mirrortrack PRIVATE MT_WITH_GUI)
endif()
