# bsr-viewer: the command line and the Qt window. The window's classes are a library of their
# own so that Qt Test drives the same code the application runs.
find_package(Qt5 REQUIRED COMPONENTS Widgets Concurrent)
find_package(nlohmann_json REQUIRED)

# The application's documents (sessions, presets, ArUco configurations, the recent files) and
# scene options:
# no Qt and no rendering, so the fuzz targets (tests/fuzz) build them alone.
add_library(bsr_documents STATIC
  src/aruco_config.cpp
  src/scene_options.cpp
  src/cli_values.cpp
  src/session.cpp
  src/preset.cpp
  src/atomic_file.cpp
  src/recent_files.cpp
)
target_include_directories(bsr_documents PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsr_documents PUBLIC bsr_io bsr_tracking bsr_core bsr_phantom CLI11::CLI11
                                    nlohmann_json::nlohmann_json PRIVATE bsr_warnings)

# The scene model, the one owner of what the window shows, and the tracking controller that
# drives it from the trackers (app/src/model). No Qt.
add_library(bsr_model STATIC
  src/model/scene_model.cpp
  src/model/ortho_slices.cpp
  src/model/tracking_controller.cpp
  src/model/aruco_thread.cpp
)
target_include_directories(bsr_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsr_model PUBLIC bsr_documents bsr_vtk_bridge bsr_core PRIVATE bsr_warnings)

# The views and how they render: camera, renderers, plane widgets, props, scheduling
# (app/src/render). No Qt: the window hosts it through app::ViewHost.
add_library(bsr_render STATIC
  src/render/view_set.cpp
  src/render/view_set_render.cpp
)
target_include_directories(bsr_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bsr_render PUBLIC bsr_model bsr_vtk_bridge BSR::vtkBSRExt bsr_core PRIVATE bsr_warnings)

add_library(bsr_gui STATIC
  src/gui/main_window.cpp
  src/gui/main_window_documents.cpp
  src/gui/main_window_menus.cpp
  src/gui/main_window_tracking.cpp
  src/gui/view_pane.cpp
  src/gui/slice_panel.cpp
  src/gui/qt_view_host.cpp
  src/gui/substance_table.cpp
  src/gui/gui_app.cpp
  src/gui/controller.cpp
  src/gui/tracking_panel.cpp
)
set_target_properties(bsr_gui PROPERTIES AUTOMOC ON)
target_include_directories(bsr_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(bsr_gui PRIVATE BSR_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
target_link_libraries(bsr_gui PUBLIC bsr_render bsr_model bsr_documents bsr_vtk_bridge bsr_core CLI11::CLI11 Qt5::Widgets Qt5::Concurrent
                              nlohmann_json::nlohmann_json
                              ${VTK_LIBRARIES} PRIVATE bsr_warnings)
vtk_module_autoinit(TARGETS bsr_gui MODULES ${VTK_LIBRARIES})

add_executable(bsr-viewer
  src/main.cpp
  src/render_command.cpp
  src/info_command.cpp
  src/compare_command.cpp
  src/vtk_options.cpp
)
target_link_libraries(bsr-viewer PRIVATE bsr_gui bsr_tracking bsr_warnings)
bsr_passive_openmp(bsr-viewer)
vtk_module_autoinit(TARGETS bsr-viewer MODULES ${VTK_LIBRARIES})

# bsr-bench: bench (plan, runner, report, plots) and stress, on the validation library
# (tests/validation); none of it is in the viewer's binary.
# The stress suite's cases, a library of their own so that the gtest suite
# (tests/app/stress_test.cpp) runs each group as a test.
add_library(bsr_stress STATIC
  bench/src/stress_command.cpp
  bench/src/stress_numeric_cases.cpp
  bench/src/stress_support.cpp
)
target_include_directories(bsr_stress PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench/src)
target_link_libraries(bsr_stress PUBLIC bsr_validation bsr_documents bsr_tracking bsr_core
                                        CLI11::CLI11 PRIVATE bsr_warnings)
add_executable(bsr-bench
  bench/src/main.cpp
  bench/src/bench_command.cpp
  bench/src/pareto_plot.cpp
)
target_link_libraries(bsr-bench PRIVATE bsr_stress bsr_validation bsr_documents bsr_vtk_bridge
                                        bsr_io bsr_tracking bsr_core CLI11::CLI11 ${VTK_LIBRARIES}
                                        bsr_warnings)
bsr_passive_openmp(bsr-bench)
vtk_module_autoinit(TARGETS bsr-bench MODULES ${VTK_LIBRARIES})

# The window's benchmarks (first picture, BSR during a camera drag): bench/bsr_gui_bench.cpp,
# run under xvfb-run.
if(BSR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bsr_gui_bench bench/bsr_gui_bench.cpp)
  target_compile_definitions(bsr_gui_bench PRIVATE BSR_SHARED_DATA_DIR="${BSR_SHARED_DATA_DIR}")
  target_link_libraries(bsr_gui_bench PRIVATE bsr_gui benchmark::benchmark bsr_warnings)
  vtk_module_autoinit(TARGETS bsr_gui_bench MODULES ${VTK_LIBRARIES})
endif()
