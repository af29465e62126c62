include(GoogleTest)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/bsr_tests.cmake)

# Formatting is part of the suite: every tracked C++ file matches .clang-format. Skipped, not
# passed, without clang-format or outside a git checkout (a source tarball).
bsr_test(NAME lint.clang_format LABELS lint NEEDS clang-format git
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
         COMMAND sh -c "if git rev-parse --git-dir >/dev/null 2>&1\nthen git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror\nelse echo 'skipped: not a git checkout' && exit 77\nfi")

# Layer `core`: bsr_core alone, no display.
add_executable(bsr_core_tests
  core/test_main.cpp
  core/validation_test.cpp
  core/normals_test.cpp
  core/footprint_test.cpp
  core/accuracy_test.cpp
  core/dirty_stages_test.cpp
  core/clip_test.cpp
  core/cut_behind_test.cpp
  core/determinism_test.cpp
  core/many_substances_test.cpp
  core/view_test.cpp
  core/threshold_test.cpp
  core/shading_test.cpp
  core/silhouette_test.cpp
)
target_include_directories(bsr_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsr_core_tests PRIVATE bsr_core bsr_phantom GTest::gtest bsr_warnings)
gtest_discover_tests(bsr_core_tests TEST_FILTER "-SliceSpacings/NoHolesTenThousand.*"
                     PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
# The accuracy issue's hole count over 10,000 seeded views per slice spacing, one test a
# spacing (tests/core/footprint_test.cpp gives the figures): zero at z/x 1, 2.5, 5 and 8.
# Labelled `core_sweep`, not `core`, so that the sanitizer run, which takes the `core` label,
# leaves out this sweep (15-30 s a spacing on a quiet machine, several times that under a
# sanitizer); the 1,000-view NoHoles tests run the same code there.
foreach(ratio 1 2_5 5 8)
  bsr_test(NAME NoHolesTenThousand.z_over_x_${ratio} LABELS core_sweep TIMEOUT 900
           COMMAND $<TARGET_FILE:bsr_core_tests>
                   --gtest_filter=SliceSpacings/NoHolesTenThousand.SeededViewsOnShapesAndThePhantom/z_over_x_${ratio})
endforeach()
if(TARGET bsr_core_bench_launcher)
  bsr_test(NAME core.openmp_wait_policy LABELS core
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/core/openmp_wait_policy.sh
                   $<TARGET_FILE:bsr_core_bench_launcher> --benchmark_filter=none)
endif()

# Layer `tracking`: poses, filters, logs and device reports, no device and no display.
add_executable(bsr_tracking_tests core/test_main.cpp tracking/tracking_test.cpp tracking/aruco_test.cpp
                                      support/synthetic_camera.cpp)
target_include_directories(bsr_tracking_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsr_tracking_tests PRIVATE bsr_tracking GTest::gtest bsr_warnings)
gtest_discover_tests(bsr_tracking_tests PROPERTIES LABELS tracking DISCOVERY_TIMEOUT 60)

if(BSR_WITH_VTK)
  # Layer `io`: the readers (vtk_bridge/io), on BSR_SHARED_DATA_DIR and on bad files they write.
  find_package(nlohmann_json REQUIRED)
  add_executable(bsr_io_tests core/test_main.cpp io/nrrd_reader_test.cpp io/nrrd_roundtrip_test.cpp
                               io/vtk_image_reader_test.cpp io/volume_loader_test.cpp
                               io/colour_table_test.cpp io/nifti_reader_test.cpp
                               io/scene_loader_test.cpp io/hostile_files_test.cpp
                               io/file_gate_test.cpp io/dicom_reader_test.cpp
                               support/dicom_series_writer.cpp)
  target_compile_definitions(bsr_io_tests PRIVATE BSR_SHARED_DATA_DIR="${BSR_SHARED_DATA_DIR}")
  target_include_directories(bsr_io_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  find_package(ZLIB REQUIRED)
  find_package(BZip2 REQUIRED)
  find_package(GDCM REQUIRED)  # the tests write their DICOM series with GDCM's writer
  target_include_directories(bsr_io_tests SYSTEM PRIVATE ${GDCM_INCLUDE_DIRS})
  target_link_libraries(bsr_io_tests PRIVATE bsr_io gdcmMSFF GTest::gtest nlohmann_json::nlohmann_json
                                             ZLIB::ZLIB BZip2::BZip2 bsr_warnings)
  gtest_discover_tests(bsr_io_tests PROPERTIES LABELS io DISCOVERY_TIMEOUT 120)

  # No uninitialised byte reaches a Volume: the short-data cases under valgrind memcheck, in
  # a loader without OpenCV (valgrind cannot start bsr-viewer). Not under the sanitizers,
  # which valgrind cannot run beside.
  add_executable(bsr_load_harness io/load_harness.cpp)
  target_link_libraries(bsr_load_harness PRIVATE bsr_io ZLIB::ZLIB bsr_warnings)
  if(NOT BSR_SANITIZE)
    bsr_test(NAME io.memcheck_short_data LABELS io NEEDS valgrind TIMEOUT 600
             COMMAND valgrind --error-exitcode=1 --errors-for-leak-kinds=none --quiet
                     $<TARGET_FILE:bsr_load_harness> --short-data ${CMAKE_CURRENT_BINARY_DIR}/short_data
             PASS_REGULAR_EXPRESSION "11 passed, 0 failed")
  endif()
endif()

if(BSR_WITH_VTK AND BSR_WITH_APP)

  # bsr-viewer is its launcher (bsr_passive_openmp): passive OpenMP waits, the user's kept.
  bsr_test(NAME app.openmp_wait_policy LABELS app
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/core/openmp_wait_policy.sh
                   $<TARGET_FILE:bsr-viewer_launcher> info --help)

  bsr_test(NAME app.info_frog_segments LABELS app NEEDS "${BSR_SHARED_DATA_DIR}/frog/frog.seg.nrrd"
           COMMAND $<TARGET_FILE:bsr-viewer> info "${BSR_SHARED_DATA_DIR}/frog/frog.seg.nrrd"
           PASS_REGULAR_EXPRESSION "segment +15 stomach +colour 0.85 0.60 0.50")
  bsr_test(NAME app.info_rejects_a_non_nrrd LABELS app
           COMMAND $<TARGET_FILE:bsr-viewer> info ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt.nrrd
           PASS_REGULAR_EXPRESSION "bsr-viewer: .*CMakeLists.txt.nrrd: cannot open the NRRD: No such file")

  # What a picture shows, measured against bounds (tests/support/png_check.cpp).
  add_executable(bsr_png_check support/png_check.cpp)
  target_link_libraries(bsr_png_check PRIVATE bsr_vtk_bridge bsr_warnings)
  bsr_test(NAME app.render_phantom_png LABELS app
           COMMAND ${CMAKE_COMMAND}
                   -DEXE=$<TARGET_FILE:bsr-viewer>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/render_phantom.png
                   -DCHECK=$<TARGET_FILE:bsr_png_check>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/app/render_phantom.cmake)
  # The one-line error must name the option and the value (a crash or a silent exit fails).
  bsr_test(NAME app.render_rejects_bad_size LABELS app
           COMMAND $<TARGET_FILE:bsr-viewer> render --phantom --method bsr --size 0x10 --out ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: --size: size 0x10 is outside")

  bsr_test(NAME app.render_frog_seg_nrrd LABELS app NEEDS "${BSR_SHARED_DATA_DIR}/frog/frog.seg.nrrd"
           COMMAND $<TARGET_FILE:bsr-viewer> render "${BSR_SHARED_DATA_DIR}/frog/frog.seg.nrrd"
                   --size 256x256 --view 30,10 --stats --out ${CMAKE_CURRENT_BINARY_DIR}/render_frog.png
           PASS_REGULAR_EXPRESSION "wrote .*render_frog.png \\(256x256, BSR\\).*in 2[0-9] substances")
  # Intensity-only input: one substance by Otsu's threshold.
  bsr_test(NAME app.render_intensity_only LABELS app
           NEEDS "${BSR_SHARED_DATA_DIR}/nrrd/head_mr_s16_bigendian.nrrd"
           COMMAND $<TARGET_FILE:bsr-viewer> render
                   --intensity "${BSR_SHARED_DATA_DIR}/nrrd/head_mr_s16_bigendian.nrrd" --size 128x128
                   --out ${CMAKE_CURRENT_BINARY_DIR}/render_mr.png
           PASS_REGULAR_EXPRESSION "substances by intensity threshold: -?[0-9.]+ \\(Otsu\\)\nwrote")
  bsr_test(NAME app.render_rejects_phantom_and_file LABELS app
           COMMAND $<TARGET_FILE:bsr-viewer> render --phantom x.nrrd --out ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: render: give either --phantom or volume files")
endif()

if(BSR_WITH_VTK AND BSR_WITH_APP)
  # Layer `render`: VTK's views beside BSR, under an X display (xvfb-run in ./test.sh).
  add_executable(bsr_render_tests core/test_main.cpp render/agreement_test.cpp render/polygon_cut_test.cpp render/vtk_settings_test.cpp
                                  render/depth_composite_test.cpp render/many_labels_test.cpp
                                  render/thin_volume_test.cpp
                                  render/baseline_test.cpp render/offscreen_window_test.cpp
                                  render/cut_opacity_test.cpp render/geometry_pass_test.cpp
                                  support/image_compare.cpp)
  target_include_directories(bsr_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(bsr_render_tests PRIVATE BSR_SHARED_DATA_DIR="${BSR_SHARED_DATA_DIR}"
                             BSR_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
  target_link_libraries(bsr_render_tests PRIVATE bsr_vtk_bridge BSR::vtkBSRExt bsr_validation GTest::gtest bsr_warnings)
  gtest_discover_tests(bsr_render_tests PROPERTIES LABELS render DISCOVERY_TIMEOUT 60)

  # The window test again under an X server of its own: in the shared one another test's
  # connection can keep the server from resetting, and the test could not fail.
  # Skipped, not missing, where xvfb-run is not installed.
  bsr_test(NAME render.offscreen_windows_own_server LABELS render NEEDS xvfb-run
           COMMAND xvfb-run -a -s "-screen 0 320x240x24" $<TARGET_FILE:bsr_render_tests>
                   --gtest_filter=OffscreenWindow.WindowsMadeAndDroppedInTurn*
           TIMEOUT 300
           PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test")

  # The small phantom the application's tests open (2 mm voxels: a second's work).
  set(small_phantom --phantom-dims 90x110x100 --spacing 2,2,2)
  # Each VTK method from the command line, and the captioned three-view comparison.
  # The picture is checked too: the head lit, in colour, in the middle. Measured on the
  # phantom (2026-12-17): 15-18 % of the pixels lit, 41-63 colours, centroid 0.02 of the
  # diagonal off centre; the bounds are half and twice the lit fraction, half the colours.
  set(png_check_head --lit 0.08,0.40 --colours 20 --centred 0.08)
  foreach(method raycast-cpu raycast-gpu surface)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/render_${method}.png)
    bsr_picture_test(NAME app.render_phantom_${method} LABELS app render OUT ${out}
                     COMMAND $<TARGET_FILE:bsr-viewer> render --phantom --method ${method}
                             ${small_phantom} --size 160x160 --view 30,20 --stats
                             --clip=-120,0,-120:120,0,-120:-120,0,120 --out ${out}
                     CHECK_ARGS ${png_check_head}
                     EXPECT "wrote .*render_${method}.png \\(160x160, ${method}\\)")
  endforeach()
  bsr_test(NAME app.bench_quick LABELS app render
           COMMAND ${CMAKE_COMMAND}
                   -DEXE=$<TARGET_FILE:bsr-bench>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_quick
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/app/bench_quick.cmake
           TIMEOUT 600)
  bsr_test(NAME app.bench_focused LABELS app render NEEDS "${BSR_SHARED_DATA_DIR}/frog/frog.seg.nrrd"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:bsr-bench>
                   "-DDATA=${BSR_SHARED_DATA_DIR}/frog/frog.seg.nrrd"
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_focused
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/app/bench_focused.cmake
           TIMEOUT 300)
  bsr_test(NAME app.bench_rejects_unknown_method LABELS app
           COMMAND $<TARGET_FILE:bsr-bench> bench --methods bsr,splat --out-dir ${CMAKE_CURRENT_BINARY_DIR}/never
           PASS_REGULAR_EXPRESSION "bsr-bench: bench: method 'splat' is not one of bsr, raycast-cpu, raycast-gpu, surface")
  bsr_test(NAME app.stress LABELS app core
           COMMAND ${CMAKE_COMMAND}
                   -DEXE=$<TARGET_FILE:bsr-bench>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/stress
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/app/stress.cmake
           TIMEOUT 600)
  bsr_test(NAME app.compare_phantom LABELS app render
           COMMAND $<TARGET_FILE:bsr-viewer> compare --phantom ${small_phantom} --size 160x160 --out ${CMAKE_CURRENT_BINARY_DIR}/compare.png
           PASS_REGULAR_EXPRESSION "wrote .*compare.png.*\nBSR +[0-9.]+ +[0-9.]+\nraycast-cpu +[0-9.]+ +[0-9.]+\nsurface")
  bsr_test(NAME app.render_rejects_unknown_method LABELS app
           COMMAND $<TARGET_FILE:bsr-viewer> render --phantom --method splat --out ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: method 'splat' is not one of bsr, raycast-cpu")
endif()

if(BSR_WITH_VTK AND BSR_WITH_APP)
  # The window's screenshot: three views, each checked as the render pictures are. Measured
  # (2026-12-17): 20 % lit in each, 179-335 colours, centroids 0.02 off centre.
  set(png_check_gui --lit 0.10,0.40 --colours 60 --centred 0.08)
  # Layer `app`: Qt Test drives the window (under xvfb-run in ./test.sh).
  find_package(Qt5 REQUIRED COMPONENTS Test)
  add_executable(bsr_gui_tests gui/main_window_test.cpp support/image_compare.cpp
                               support/dicom_series_writer.cpp)
  set_target_properties(bsr_gui_tests PROPERTIES AUTOMOC ON)
  target_include_directories(bsr_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(bsr_gui_tests PRIVATE
                             BSR_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
  find_package(GDCM REQUIRED)
  target_include_directories(bsr_gui_tests SYSTEM PRIVATE ${GDCM_INCLUDE_DIRS})
  target_link_libraries(bsr_gui_tests PRIVATE bsr_gui bsr_validation gdcmMSFF Qt5::Test bsr_warnings)
  bsr_test(NAME app.gui_main_window LABELS app vtk
           COMMAND $<TARGET_FILE:bsr_gui_tests>)
  add_executable(bsr_controller_tests gui/controller_test.cpp)
  set_target_properties(bsr_controller_tests PROPERTIES AUTOMOC ON)
  target_link_libraries(bsr_controller_tests PRIVATE bsr_gui Qt5::Test bsr_warnings)
  bsr_test(NAME app.gui_controller LABELS app
           COMMAND $<TARGET_FILE:bsr_controller_tests>)
  add_executable(bsr_tracking_gui_tests gui/tracking_bindings_test.cpp support/synthetic_camera.cpp)
  target_include_directories(bsr_tracking_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(bsr_tracking_gui_tests PROPERTIES AUTOMOC ON)
  target_link_libraries(bsr_tracking_gui_tests PRIVATE bsr_gui Qt5::Test bsr_warnings)
  bsr_test(NAME tracking.gui_bindings LABELS tracking app
           COMMAND $<TARGET_FILE:bsr_tracking_gui_tests>)
  # The screenshot waits for the whole log (10 s); the window says how many poses moved a
  # prop, and where the log's last plane pose (40 mm posterior of the centre, unrotated) put
  # the plane. (How many depends on how fast the three views render: 39 of the log's 903 on
  # llvmpipe, 2026-12-17, where each tick that moves the plane waits for every view.)
  bsr_picture_test(NAME tracking.replay_demo_log LABELS tracking app
                   OUT ${CMAKE_CURRENT_BINARY_DIR}/replay.png
                   COMMAND $<TARGET_FILE:bsr-viewer> ${small_phantom}
                           --replay ${PROJECT_SOURCE_DIR}/resources/poses/demo.csv
                           --screenshot ${CMAKE_CURRENT_BINARY_DIR}/replay.png
                   CHECK_ARGS --panes 3 ${png_check_gui}
                   EXPECT "applied [1-9][0-9]* tracked poses. the plane.s centre at -?0.0, 40.0, -?0.0 mm from the volume.s.*wrote .*replay.png"
                   TIMEOUT 120)
  bsr_test(NAME tracking.replay_rejects_a_bad_log LABELS tracking app
           COMMAND $<TARGET_FILE:bsr-viewer> ${small_phantom} --replay ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt --screenshot ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: .*CMakeLists.txt:1: the header is not time_s,prop")
  bsr_test(NAME tracking.aruco_rejects_a_bad_config LABELS tracking app
           COMMAND $<TARGET_FILE:bsr-viewer> ${small_phantom} --aruco ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt --screenshot ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: .*CMakeLists.txt: not a valid ArUco configuration")
  bsr_test(NAME tracking.aruco_names_a_missing_camera_file LABELS tracking app
           COMMAND $<TARGET_FILE:bsr-viewer> ${small_phantom} --aruco ${PROJECT_SOURCE_DIR}/tests/tracking/missing_video.json --screenshot ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: .*no_such_video.avi: cannot open")
  # A pose log recorded into a folder: refused at once, not lost at the end of the session.
  bsr_test(NAME app.record_into_a_folder_is_refused LABELS tracking app
           COMMAND $<TARGET_FILE:bsr-viewer> ${small_phantom} --record ${CMAKE_CURRENT_BINARY_DIR} --screenshot ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: .*: cannot record there \\(it is a folder")
  bsr_picture_test(NAME app.gui_screenshot LABELS app render
                   OUT ${CMAKE_CURRENT_BINARY_DIR}/gui_screenshot.png
                   COMMAND $<TARGET_FILE:bsr-viewer> ${small_phantom}
                           --screenshot ${CMAKE_CURRENT_BINARY_DIR}/gui_screenshot.png
                   CHECK_ARGS --panes 3 ${png_check_gui}
                   EXPECT "wrote .*gui_screenshot.png")
  # The same at once after opening a small label map, whose views were ready before Qt had
  # given the panes their windows (tests/app/screenshot_small_label_map.sh). Measured
  # (2026-12-25): 20 % lit in each pane, 162-178 colours, centroids 0.011-0.015 off centre.
  bsr_test(NAME app.gui_screenshot_small_label_map LABELS app render NEEDS python3
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/screenshot_small_label_map.sh
                   $<TARGET_FILE:bsr-viewer> $<TARGET_FILE:bsr_png_check>
                   ${CMAKE_CURRENT_BINARY_DIR}/small_label_map ${png_check_gui})
  # The window's drag benchmark runs (a layout change once broke it unnoticed) and does what
  # its figure assumes: each step of the drag renders one BSR frame and no VTK frame. With the
  # VTK views hidden, the window fits the suite's 1280x1024 screen.
  if(TARGET bsr_gui_bench)
    bsr_test(NAME app.gui_bench_camera_drag LABELS app render
             NEEDS "${BSR_SHARED_DATA_DIR}/frog/frog.seg.nrrd"
             COMMAND $<TARGET_FILE:bsr_gui_bench> --benchmark_filter=CameraDrag/vtk_visible:0
             PASS_REGULAR_EXPRESSION "bsr_frames_per_step=1 .*vtk_renders=0 width=512"
             TIMEOUT 300)
  endif()
  # A file that is not JSON: one line naming it, no window left waiting.
  bsr_test(NAME app.gui_rejects_bad_session LABELS app
           COMMAND $<TARGET_FILE:bsr-viewer> --session ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt --screenshot ${CMAKE_CURRENT_BINARY_DIR}/never.png
           PASS_REGULAR_EXPRESSION "bsr-viewer: .*CMakeLists.txt: not a valid session")
endif()

if(BSR_WITH_VTK AND BSR_WITH_APP)
  # The tracker-to-vtkTransform bridge, no display.
  add_executable(bsr_tracker_bridge_tests core/test_main.cpp tracking/tracker_bridge_test.cpp)
  target_link_libraries(bsr_tracker_bridge_tests PRIVATE bsr_vtk_bridge GTest::gtest bsr_warnings)
  gtest_discover_tests(bsr_tracker_bridge_tests PROPERTIES LABELS "tracking;vtk" DISCOVERY_TIMEOUT 60)

  # Layer `app`: the application's own code without a window (presets).
  add_executable(bsr_app_tests core/test_main.cpp app/preset_test.cpp app/aruco_config_test.cpp
                             app/session_calibration_test.cpp app/hostile_documents_test.cpp
                             app/scene_model_test.cpp app/recent_files_test.cpp
                             app/ortho_slices_test.cpp)
  target_compile_definitions(bsr_app_tests PRIVATE BSR_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
  target_include_directories(bsr_app_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bsr_app_tests PRIVATE bsr_gui GTest::gtest bsr_warnings)
  gtest_discover_tests(bsr_app_tests PROPERTIES LABELS app DISCOVERY_TIMEOUT 60)

  # The stress suite's groups as tests (app/bench/src/stress_*.cpp), one test a group.
  add_executable(bsr_stress_tests core/test_main.cpp app/stress_test.cpp)
  target_link_libraries(bsr_stress_tests PRIVATE bsr_stress GTest::gtest bsr_warnings)
  gtest_discover_tests(bsr_stress_tests PROPERTIES LABELS "app;core" TIMEOUT 600
                       DISCOVERY_TIMEOUT 60)

  # The view set without Qt: offscreen windows, a queue for a host. Linked without Qt.
  add_executable(bsr_view_set_tests core/test_main.cpp app/view_set_test.cpp)
  target_compile_definitions(bsr_view_set_tests PRIVATE BSR_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")
  target_link_libraries(bsr_view_set_tests PRIVATE bsr_render GTest::gtest bsr_warnings)
  vtk_module_autoinit(TARGETS bsr_view_set_tests MODULES ${VTK_LIBRARIES})
  gtest_discover_tests(bsr_view_set_tests PROPERTIES LABELS "app;vtk" DISCOVERY_TIMEOUT 60)
endif()
