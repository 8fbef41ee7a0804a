// cboscan: check the state of known objects in depth frames. Exit status: 0 success, 1 bad input
// or runtime error, 2 wrong usage.
#include "commands.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/version.hpp>

#include <fmt/core.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"cboscan: object states from depth frames by spatial template matching", "cboscan"};
  app.set_version_flag("--version", std::string("cboscan ") + CBOSTM_VERSION);
  app.require_subcommand(1);
  cboscan::add_classify_command(app);
  cboscan::add_record_command(app);
  cboscan::add_eval_command(app);
  cboscan::add_metrics_command(app);
  cboscan::add_synth_command(app);
  cboscan::add_patrol_command(app);
  cboscan::add_fleet_command(app);
  cboscan::add_map_command(app);
  cboscan::add_peers_command(app);
  cboscan::add_bag_command(app);
  cboscan::add_show_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const std::exception& e) {
    // One line per message, whatever bytes a file name quoted in it holds.
    fmt::print(stderr, "cboscan: error: {}\n", cbostm::one_line(e.what()));
    return 1;
  }
  return 0;
}
