#pragma once
// The central side of the fleet: subscribes to every robot's messages (a persistent session, QoS 1,
// so the broker keeps them while the server is down), merges each into the central map with the
// robot's last seq (what has arrived together in one transaction), and only after the commit
// acknowledges it. Killed at any moment it
// loses nothing: what was not committed is not acknowledged, and the robot sends it again.
#include <cbostm/fleet/broker.hpp>
#include <cbostm/map/semantic_map.hpp>

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

namespace cbostm {

struct ServerConfig {
  BrokerOptions broker;
  std::string topic_prefix;  // subscribes to PREFIX/+/frames
  double idle_exit = 0.0;    // [s] stop after this long without a message; 0 = never
};

struct ServerTotals {
  std::size_t merged = 0, duplicates = 0, out_of_order = 0, rejected = 0;
};

class FleetServer {
 public:
  // `central` and `site` (may be null: any robot and object) must outlive the server; `log` gets
  // one line per refused message and per connection change.
  FleetServer(ServerConfig config, SemanticMap& central, const Site* site, std::function<void(const std::string&)> log);
  ~FleetServer();
  FleetServer(const FleetServer&) = delete;
  FleetServer& operator=(const FleetServer&) = delete;

  // Runs until `stop` or idle_exit. Throws cbostm::Error for bad options, or in a build without MQTT.
  ServerTotals run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbostm
