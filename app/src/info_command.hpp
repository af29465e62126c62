#pragma once
#include <CLI/CLI.hpp>

namespace bsr::app {

// `bsr-viewer info FILE...`: what each file holds.
void add_info_command(CLI::App& app);

}  // namespace bsr::app
