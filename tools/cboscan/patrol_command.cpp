// Placeholder until the patrol subcommand lands; replaced by its owner.
#include "commands.hpp"
namespace cboscan {
void add_patrol_command(CLI::App& app) { (void)app; }
}  // namespace cboscan
