// bsr-bench: the measurements a sceptic reruns, out of the viewer's binary. `bench` (every
// method's run time against its error, one process, one camera) and `stress` (numerical
// stability). main only dispatches and turns every error into one line.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "bench_command.hpp"
#include "bsr/error.hpp"
#include "stress_command.hpp"

int main(int argc, char** argv) {
  try {
    CLI::App app{"bsr-bench: run time against error for every method, and numerical stability"};
    app.require_subcommand(1, 1);
    int exit_code = 0;
    bsr::app::add_bench_command(app, exit_code);
    bsr::app::add_stress_command(app, exit_code);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (exit_code != 0) return exit_code;
  } catch (const bsr::Error& e) {
    std::fprintf(stderr, "bsr-bench: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bsr-bench: internal error: %s\n", e.what());
    return 2;
  } catch (...) {
    std::fprintf(stderr, "bsr-bench: internal error of unknown type\n");
    return 2;
  }
  return 0;
}
