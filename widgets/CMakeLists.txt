# Reusable ImGui widgets: depend on ImGui and GL, never on engine/.
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(mt_imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(mt_imgui_backends PUBLIC /usr/include/imgui/backends ${PROJECT_SOURCE_DIR})
target_compile_definitions(mt_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
# the backend calls GL through our function table (widgets/gl_api.h)
set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp PROPERTIES
  COMPILE_OPTIONS "-include;${PROJECT_SOURCE_DIR}/widgets/gl_api.h")
target_link_libraries(mt_imgui_backends PUBLIC PkgConfig::IMGUI glfw)

mt_add_library(mt_widgets
  SOURCES gl_api.cc texture.cc image_view.cc
  DEPS PkgConfig::IMGUI mt_imgui_backends)
