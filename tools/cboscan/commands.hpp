#pragma once
// Each subcommand registers itself on the app; its callback throws cbostm::Error on bad input,
// which main() turns into one line on stderr and exit status 1.
#include <CLI/CLI.hpp>

namespace cboscan {

void add_classify_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_metrics_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_patrol_command(CLI::App& app);
void add_fleet_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_peers_command(CLI::App& app);
void add_bag_command(CLI::App& app);
void add_show_command(CLI::App& app);

}  // namespace cboscan
