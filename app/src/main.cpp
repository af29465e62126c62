// bsr-viewer: main only dispatches to the subcommands and turns every error into one line.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "bench_command.hpp"
#include "bsr/error.hpp"
#include "compare_command.hpp"
#include "gui/gui_app.hpp"
#include "info_command.hpp"
#include "render_command.hpp"
#include "stress_command.hpp"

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
    int exit_code = 0;
    bsr::app::add_stress_command(app, exit_code);
    bsr::app::add_bench_command(app, exit_code);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (app.get_subcommands().empty()) return bsr::gui::run_gui(gui, argc, argv);
    if (exit_code != 0) return exit_code;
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
