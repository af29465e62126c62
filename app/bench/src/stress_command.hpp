#pragma once
#include <CLI/CLI.hpp>

namespace bsr::app {

// `bsr-bench stress --out-dir DIR [--quick]`: the numerical stability suite. Each check
// prints PASS, FAIL or SKIP with its measured figure and bound; DIR/stress.csv holds them all;
// exit_code becomes 1 if any check failed.
void add_stress_command(CLI::App& app, int& exit_code);

}  // namespace bsr::app
