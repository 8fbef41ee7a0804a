// Placeholder until the map subcommand lands; replaced by its owner.
#include "commands.hpp"
namespace cboscan {
void add_map_command(CLI::App& app) { (void)app; }
}  // namespace cboscan
