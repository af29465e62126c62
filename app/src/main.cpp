// bsr-viewer: main only dispatches to the subcommands and turns every error into one line.
// The window, render, compare and info; the measurements are bsr-bench's (app/bench/).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "bsr/error.hpp"
#include "compare_command.hpp"
#include "gui/gui_app.hpp"
#include "info_command.hpp"
#include "render_command.hpp"

int main(int argc, char** argv) {
  try {
    CLI::App app{"bsr-viewer: Buffered Surface Rendering of segmented volumes"};
    // No subcommand: the window (on the phantom, or on the files named).
    app.require_subcommand(0, 1);
    bsr::gui::GuiOptions gui;
    bsr::gui::add_gui_options(app, gui);
    bsr::app::add_render_command(app);
    bsr::app::add_info_command(app);
    bsr::app::add_compare_command(app);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (app.get_subcommands().empty()) return bsr::gui::run_gui(gui, argc, argv);
  } catch (const bsr::Error& e) {
    std::fprintf(stderr, "bsr-viewer: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bsr-viewer: internal error: %s\n", e.what());
    return 2;
  } catch (...) {
    std::fprintf(stderr, "bsr-viewer: internal error of unknown type\n");
    return 2;
  }
  return 0;
}
