#pragma once
#include <CLI/CLI.hpp>

namespace bsr::app {

// `bsr-viewer compare`: BSR, a VTK ray cast and VTK surfaces of one scene on one camera,
// side by side in one captioned PNG with each view's frame times.
void add_compare_command(CLI::App& app);

}  // namespace bsr::app
