// Placeholder until the peers subcommand lands; replaced by its owner.
#include "commands.hpp"
namespace cboscan {
void add_peers_command(CLI::App& app) { (void)app; }
}  // namespace cboscan
