// cboscan fleet serve: the central map of a site's robots, fed through an MQTT broker (docs/fleet.md).
#include "broker_options.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/fleet/fleet_server.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/match/site.hpp>

#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <memory>
#include <optional>

namespace cboscan {
namespace {

struct FleetOptions {
  std::string broker;
  std::string map;
  std::string site;
  double idle_exit = 0.0;
  bool quiet = false;
  BrokerCli fleet;
};

std::atomic<bool> g_stop{false};
extern "C" void on_fleet_signal(int) { g_stop = true; }

void serve(const FleetOptions& o) {
  // First: a stop asked for while the map opens still ends in the summary.
  std::signal(SIGINT, on_fleet_signal);
  std::signal(SIGTERM, on_fleet_signal);
  if (!cbostm::mqtt_available())
    throw cbostm::Error("fleet serve: this cbostm was built without MQTT (libmosquitto); see docs/fleet.md");
  std::optional<cbostm::Site> site;
  if (!o.site.empty()) site = cbostm::load_site(o.site);
  if (o.site.empty() && o.fleet.topic_prefix.empty())
    throw cbostm::Error("fleet serve: give --site SITE or --topic-prefix (the robots' topics are under it)");
  cbostm::SemanticMap central(o.map);
  if (site) central.transaction([&] { central.sync_objects(*site); });
  cbostm::ServerConfig config;
  config.broker = o.fleet.broker;
  config.broker.url = o.broker;
  config.topic_prefix = topic_prefix(o.fleet, o.site);
  config.idle_exit = o.idle_exit;
  cbostm::FleetServer server(config, central, site ? &*site : nullptr, [&](const std::string& line) {
    fmt::print(stderr, "cboscan: fleet: {}\n", cbostm::one_line(line));
  });
  const auto t0 = std::chrono::steady_clock::now();
  const cbostm::ServerTotals t = server.run(g_stop);
  const auto c = central.counts();
  fmt::print(stderr,
             "cboscan: fleet: {} messages merged, {} duplicates, {} out of order (sent again), {} rejected; {:.1f} s{}\n",
             t.merged, t.duplicates, t.out_of_order, t.rejected,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
             g_stop ? " (stopped by a signal)" : "");
  if (!o.quiet)
    for (const auto& r : central.fleet_robots())
      fmt::print(stderr, "cboscan: fleet: robot {}: {} messages merged, last seq {}\n", r.robot, r.merged, r.last_seq);
  fmt::print(stderr,
             "cboscan: fleet: central map {}: {} frames ({} skipped), {} observations, {} alerts ({} open); {} messages "
             "rejected in all\n",
             o.map, c.frames, c.skipped, c.observations, c.alerts, c.open_alerts, central.fleet_rejected());
}

}  // namespace

void add_fleet_command(CLI::App& app) {
  auto o = std::make_shared<FleetOptions>();
  CLI::App* cmd = app.add_subcommand("fleet", "The site's central map, fed by every robot through an MQTT broker");
  cmd->require_subcommand(1);
  CLI::App* s = cmd->add_subcommand("serve", "Merge the robots' messages into the central map as they come");
  s->footer("Robots publish with `cboscan patrol --publish mqtt://HOST:PORT --robot NAME`. The central map is a\n"
            "semantic map like a robot's, plus the robot of each row: `cboscan map show|history|alerts|export`\n"
            "read it. Stop it at any moment (even kill -9): nothing is lost (docs/fleet.md).");
  s->add_option("--broker", o->broker, "The broker, mqtt://HOST:PORT or mqtts://HOST:PORT")->required();
  s->add_option("--map", o->map, "Central map (SQLite database; created if missing)")->required();
  s->add_option("--site", o->site,
                "Site file: only its robots and objects are merged (without it: any robot, any object)")
      ->check(CLI::ExistingFile);
  s->add_option("--idle-exit", o->idle_exit, "Stop after this many seconds without a message (0 = never)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  s->add_flag("--quiet", o->quiet, "Log only refused messages and the summary");
  add_broker_options(*s, o->fleet);
  s->callback([o] { serve(*o); });
}

}  // namespace cboscan
