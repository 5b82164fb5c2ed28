// ismc: robust control of serial manipulators, from the paper to the robot. See docs/cli.md.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli_util.hpp"
#include "commands.hpp"
#include "ismc/core/errors.hpp"
#include "ismc/run/interrupt.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ismc: improved sliding mode control of serial manipulators (Korayem et al., 2017)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ismc 0.1.0");
  ismc::app::register_model(app);
  ismc::app::register_dynamics(app);
  ismc::app::register_ik(app);
  ismc::app::register_simulate(app);
  ismc::app::register_compare(app);
  ismc::app::register_dlcc(app);
  ismc::app::register_sweep(app);
  ismc::app::register_reproduce(app);
  ismc::app::register_pil(app);
  ismc::app::register_tune(app);
  // Every command stops on SIGINT, SIGTERM and SIGHUP within a second, leaving its outputs as they were and no
  // child process (run/interrupt.hpp).
  ismc::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(ismc::ErrorKind::usage);
  } catch (const ismc::Interrupted&) {
    // A command that stopped itself between jobs; its staging folders are gone by now (their destructors ran).
    ismc::app::end_interrupted("interrupted; the outputs are as they were before the command");
  } catch (const ismc::InputError& e) {
    std::fprintf(stderr, "ismc: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ismc: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
