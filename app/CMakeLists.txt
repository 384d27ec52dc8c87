# The command line is built on the engine alone; the GUI parts join it when
# MIRRORTRACK_GUI is on.
mt_add_library(mt_cli
  SOURCES cli_common.cc cli_simulate.cc
  DEPS mt_sim CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(mirrortrack main.cc)
target_link_libraries(mirrortrack PRIVATE mt_cli)
mt_target_defaults(mirrortrack)
