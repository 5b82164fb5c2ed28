#pragma once
// Each subcommand of the ismc program lives in its own cmd_*.cpp and registers itself on the app.
#include <CLI/CLI.hpp>

namespace ismc::app {

void register_model(CLI::App& app);
void register_dynamics(CLI::App& app);
void register_ik(CLI::App& app);
void register_simulate(CLI::App& app);
void register_compare(CLI::App& app);
void register_dlcc(CLI::App& app);
void register_sweep(CLI::App& app);
void register_reproduce(CLI::App& app);
void register_pil(CLI::App& app);
void register_tune(CLI::App& app);

}  // namespace ismc::app
