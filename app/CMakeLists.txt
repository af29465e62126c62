# bsr-viewer: the command line (and, with the viewer issue, the Qt window).
add_executable(bsr-viewer
  src/main.cpp
  src/cli_values.cpp
  src/render_command.cpp
  src/info_command.cpp
  src/compare_command.cpp
  src/scene_options.cpp
  src/vtk_options.cpp
)
target_link_libraries(bsr-viewer PRIVATE bsr_vtk_bridge bsr_core CLI11::CLI11 bsr_warnings)
