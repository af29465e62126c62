#pragma once
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../scene_options.hpp"

namespace bsr::gui {

// The window's command line: `bsr-viewer [LABELS [--intensity FILE]] [--screenshot F.png]`;
// with no file, the built-in phantom.
struct GuiOptions {
  app::SceneOptions scene;
  std::string raycast = "raycast-cpu";
  std::string session;      // reopen a saved session
  std::string replay;       // a pose log to drive the props with
  bool spacemouse = false;  // drive the props with a SpaceMouse
  std::string aruco;        // an ArUco configuration (camera or video, markers per prop)
  std::string record;       // record every pose to this log, written when the window closes
  std::string screenshot;   // render once, save all views there, exit
  std::string layout;       // comparison or four-up; empty: the session's, or comparison
  std::string preset;       // a preset applied to the substances once they are open
};

void add_gui_options(CLI::App& app, GuiOptions& o);

// Runs the Qt application; returns its exit status. Loading runs off the GUI thread behind a
// progress dialog that can cancel it; a load error is shown as the I/O layer's one line.
int run_gui(const GuiOptions& o, int argc, char** argv);

}  // namespace bsr::gui
