#pragma once
#include <CLI/CLI.hpp>

namespace bsr::app {

// `bsr-viewer render`: one view of one method to PNG.
void add_render_command(CLI::App& app);

}  // namespace bsr::app
