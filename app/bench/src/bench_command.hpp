#pragma once
#include <CLI/CLI.hpp>

namespace bsr::app {

// `bsr-bench bench [--phantom] [--data LABELS [--intensity FILE]]... [--quick]
//   [--sizes 256,512] [--methods bsr,raycast-cpu] [--threads 2] --out-dir DIR`:
// every method's run time against its error in one process, same camera and output size;
// DIR/results.csv, DIR/pareto.png, DIR/images/, DIR/report.md. --sizes, --methods and
// --threads replace the plan's lists for a focused comparison.
void add_bench_command(CLI::App& app, int& exit_code);

}  // namespace bsr::app
