// Placeholder until the synth subcommand lands; replaced by its owner.
#include "commands.hpp"
namespace cboscan {
void add_synth_command(CLI::App& app) { (void)app; }
}  // namespace cboscan
