#pragma once
// The robot side of the fleet: sends its map's outbox to the broker from a thread of its own, so
// the patrol never waits for the link. QoS 1, in seq order, a bounded window of messages in flight;
// a message is forgotten only when the server's acknowledgement (PREFIX/ROBOT/ack: the highest seq
// merged and committed) covers it. Without an ack for `ack_timeout`, and after each reconnect, the
// window is sent again from the first message not acknowledged (go-back-N). docs/fleet.md.
#include <cbostm/fleet/broker.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace cbostm {

struct PublisherConfig {
  BrokerOptions broker;
  std::string robot;         // the name the central map knows this robot (its map) by
  std::string topic_prefix;  // e.g. "cbostm/v1/office1"
  std::size_t window = 64;   // messages sent and not yet acknowledged
  double ack_timeout = 3.0;  // [s]
};

struct PublisherStatus {
  std::size_t waiting = 0;   // messages in the outbox (not yet acknowledged)
  std::int64_t acked = 0;    // the highest seq the server acknowledged
  bool connected = false;
  std::size_t published = 0;  // publish calls, resends included
  std::size_t resends = 0;    // times the window went back
  std::size_t connects = 0;
  std::string last_error;     // of the last failed connection, empty if none
};

class FleetPublisher {
 public:
  // Starts the thread. The map must have its outbox enabled (SemanticMap::enable_outbox). Throws
  // cbostm::Error for a bad url or options, or in a build without MQTT.
  FleetPublisher(PublisherConfig config, const std::filesystem::path& map);
  ~FleetPublisher();  // stops the thread; what is not acknowledged stays in the outbox
  FleetPublisher(const FleetPublisher&) = delete;
  FleetPublisher& operator=(const FleetPublisher&) = delete;

  // Waits until the outbox is empty or `seconds` passed; returns the messages still waiting.
  std::size_t wait_drained(double seconds);
  [[nodiscard]] PublisherStatus status() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cbostm
