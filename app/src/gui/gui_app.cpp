#include "gui_app.hpp"

#include <QVTKOpenGLStereoWidget.h>
#include <QApplication>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTimer>

#include <cstdio>
#include <memory>
#include <optional>

#include "bsr/error.hpp"
#include "cli_values.hpp"
#include "controller.hpp"
#include "main_window.hpp"
#include "session.hpp"

namespace bsr::gui {

void add_gui_options(CLI::App& app, GuiOptions& o) {
  app::add_scene_options(&app, o.scene);
  app.add_option("--raycast", o.raycast, "The ray cast view: raycast-cpu or raycast-gpu")
      ->capture_default_str();
  app.add_option("--session", o.session,
                 "Reopen a saved session (files, substances, camera, plane)");
  app.add_option("--replay", o.replay,
                 "Drive the head, plane and wand props from a recorded pose log (CSV)");
  app.add_flag("--spacemouse", o.spacemouse,
               "Drive the head, plane and wand with a 3Dconnexion SpaceMouse (hidapi)");
  app.add_option("--aruco", o.aruco,
                 "Drive the props with ArUco markers: a JSON file naming the camera or video, "
                 "the intrinsics and each prop's marker (resources/tracking/aruco_example.json)");
  app.add_option("--record", o.record,
                 "Record every tracked pose to this pose log (CSV), written when the window "
                 "closes");
  app.add_option("--layout", o.layout,
                 "comparison (BSR, ray cast and surfaces side by side) or four-up (the axial, "
                 "sagittal and coronal slices and BSR)")
      ->check(CLI::IsMember({"comparison", "four-up"}));
  app.add_option("--preset", o.preset,
                 "Apply a preset to the substances once open (resources/presets/*.json; as the "
                 "Presets menu does, and undoable)");
  app.add_option("--screenshot", o.screenshot,
                 "Open the window, render once, save the visible views to this PNG, exit");
}

int run_gui(const GuiOptions& o, int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLStereoWidget::defaultFormat());
  QApplication qt(argc, argv);
  app::SceneOptions scene = o.scene;
  if (scene.files.empty() && scene.intensity.empty()) scene.phantom = true;
  const vtk::VtkMethod raycast = vtk::parse_vtk_method(o.raycast);
  const ClipExtent cut = app::parse_cut("--cut", o.scene.cut);
  // Read before the window opens: a bad preset is refused before any loading.
  const std::optional<app::Preset> preset =
      o.preset.empty() ? std::nullopt : std::optional<app::Preset>(app::load_preset(o.preset));
  if (raycast == vtk::VtkMethod::Surface) {
    throw Error("--raycast must be raycast-cpu or raycast-gpu");
  }
  // A user's recent files, kept where the desktop keeps configuration (~/.config on Linux);
  // a --screenshot run has no user and keeps none.
  const bool interactive = o.screenshot.empty();
  const QString config = QStandardPaths::writableLocation(QStandardPaths::GenericConfigLocation);
  const std::string recent_path =
      interactive && !config.isEmpty() ? (config + "/bsr-viewer/recent.json").toStdString() : "";
  Controller controller(raycast, interactive, recent_path);
  const std::string error =
      o.session.empty() ? controller.open(scene, std::nullopt) : controller.open_session(o.session);
  if (!error.empty()) return 1;
  MainWindow* window = controller.window();
  if (!o.layout.empty()) window->set_layout(*app::parse_layout(o.layout));
  // A session keeps its own cut.
  if (o.session.empty()) window->model().set_cut_extent(cut);
  if (preset) {
    const std::size_t matched = window->apply_preset(*preset);
    std::printf("preset '%s' matched %zu substance%s\n", preset->name.c_str(), matched,
                matched == 1 ? "" : "s");
  }
  if (!o.replay.empty()) window->start_replay(o.replay);
  if (o.spacemouse) window->start_spacemouse();
  if (!o.aruco.empty()) window->start_aruco(o.aruco);
  if (!o.record.empty()) window->start_recording(o.record);
  if (!o.screenshot.empty()) {
    int status = 0;
    auto shoot = [&] {
      try {
        MainWindow* w = controller.window();
        if (!o.replay.empty()) {
          // What the log's last poses did: the plane's centre against the volume's.
          const app::PlaneRect& p = w->model().plane();
          const glm::dvec3 d = 0.5 * (p.point1 + p.point2) - w->model().volume().center_world();
          std::printf(
              "applied %zu tracked poses; the plane's centre at %.1f, %.1f, %.1f mm "
              "from the volume's\n",
              w->poses_applied(), d.x, d.y, d.z);
        }
        w->save_screenshot(o.screenshot);
        std::printf("wrote %s\n", o.screenshot.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bsr-viewer: %s\n", e.what());
        status = 1;
      }
      qt.exit(status);
    };
    // With a replay, the picture is of its end: every pose of the log applied.
    QTimer poll;
    poll.setInterval(50);
    QObject::connect(&poll, &QTimer::timeout, window, [&] {
      if (o.replay.empty() || controller.window()->replay_finished()) {
        poll.stop();
        shoot();
      }
    });
    poll.start();
    qt.exec();
    return status;
  }
  return qt.exec();
}

}  // namespace bsr::gui
