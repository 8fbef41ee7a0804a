#include <cbostm/fleet/fleet_server.hpp>

#include "fleet/mqtt_client.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/map/fleet_message.hpp>

#include <fmt/core.h>

#include <chrono>
#include <map>
#include <utility>
#include <vector>

namespace cbostm {

using Clock = std::chrono::steady_clock;

namespace {

// Messages merged in one commit at most: one fsync covers them, and a robot's ack waits no longer
// than the batch takes.
constexpr std::size_t kBatch = 200;

// The default client id is fixed per prefix: the broker keeps the session's messages under it.
std::string server_client_id(const std::string& prefix) {
  std::string id = "cbostm-fleet-server-" + prefix;
  for (char& c : id)
    if (c == '/' || c == '+' || c == '#') c = '_';
  return id;
}

}  // namespace

struct FleetServer::Impl {
  ServerConfig config;
  SemanticMap& central;
  const Site* site;
  std::function<void(const std::string&)> log;
  fleet_detail::MqttClient client;
  ServerTotals totals;
  Clock::time_point last_message = Clock::now();

  Impl(ServerConfig c, SemanticMap& map, const Site* s, std::function<void(const std::string&)> l)
      : config(std::move(c)), central(map), site(s), log(std::move(l)),
        client(config.broker,
               config.broker.client_id.empty() ? server_client_id(config.topic_prefix) : config.broker.client_id, false,
               {[this] { connected(); }, [this] { say("disconnected from the broker; reconnecting"); },
                [this](const std::string& t, std::string p) { message(t, std::move(p)); }}) {}

  void say(const std::string& line) {
    if (log) log(line);
  }

  void connected() {
    client.subscribe(config.topic_prefix + "/+/frames", 1);
    say(fmt::format("connected to {}, subscribed to {}/+/frames", config.broker.url, config.topic_prefix));
  }

  void acknowledge(const std::string& robot, const std::string& map_id, std::int64_t seq) {
    // Retained: a robot that (re)connects learns at once how far the central map got.
    client.publish(ack_topic(config.topic_prefix, robot),
                   fmt::format("{{\"v\":1,\"map\":\"{}\",\"seq\":{}}}", map_id, seq), 1, true);
  }

  void message(const std::string& topic, std::string payload) {
    last_message = Clock::now();
    pending.push_back({topic, robot_of_frames_topic(config.topic_prefix, topic), std::move(payload)});
  }

  // What has arrived, merged in one commit (one fsync for the lot), then acknowledged: per robot,
  // the last seq merged.
  void merge_pending() {
    if (pending.empty()) return;
    std::vector<FleetMerge> results;
    try {
      results = central.merge_fleet_messages(pending, site);
    } catch (const std::exception& e) {
      // The central map could not be written: nothing acknowledged, so the robots send it again.
      totals.rejected += pending.size();
      say(fmt::format("cannot merge {} messages: {}", pending.size(), one_line(e.what())));
      pending.clear();
      return;
    }
    std::map<std::string, std::pair<std::string, std::int64_t>> acks;  // robot -> map id, seq
    for (std::size_t i = 0; i < results.size(); ++i) {
      const FleetMerge& r = results[i];
      const FleetIncoming& m = pending[i];
      switch (r.status) {
        case FleetMerge::Status::merged: ++totals.merged; break;
        case FleetMerge::Status::duplicate: ++totals.duplicates; break;
        case FleetMerge::Status::out_of_order: ++totals.out_of_order; continue;  // the robot goes back to its ack
        case FleetMerge::Status::rejected:
          ++totals.rejected;
          say(fmt::format("rejected {} bytes on {}{}: {}", m.payload.size(), one_line(m.topic),
                          r.seq > 0 ? fmt::format(" (seq {})", r.seq) : std::string(), one_line(r.reason)));
          continue;
      }
      acks[r.robot] = {map_id_of(m.payload), r.last_seq};
    }
    pending.clear();
    for (const auto& [robot, ack] : acks) acknowledge(robot, ack.first, ack.second);
  }

  std::vector<FleetIncoming> pending;  // received, not yet merged

  // The "map" of a message already merged (so well-formed): the ack names it.
  static std::string map_id_of(const std::string& payload) {
    const auto at = payload.find("\"map\":\"");
    if (at == std::string::npos) return {};
    const auto end = payload.find('"', at + 7);
    return end == std::string::npos ? std::string() : payload.substr(at + 7, end - at - 7);
  }
};

FleetServer::FleetServer(ServerConfig config, SemanticMap& central, const Site* site,
                         std::function<void(const std::string&)> log)
    : impl_(std::make_unique<Impl>(std::move(config), central, site, std::move(log))) {
  if (impl_->config.topic_prefix.empty()) throw Error("fleet serve: no topic prefix");
}

FleetServer::~FleetServer() = default;

ServerTotals FleetServer::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  s.last_message = Clock::now();
  std::string error_said;
  while (!stop) {
    s.client.step(50);
    // Whatever else is there already, up to a batch, goes into the same commit.
    const auto until = Clock::now() + std::chrono::milliseconds(20);
    while (!s.pending.empty() && s.pending.size() < kBatch && Clock::now() < until) {
      const std::size_t before = s.pending.size();
      s.client.step(0);
      if (s.pending.size() == before) break;
    }
    s.merge_pending();
    if (!s.client.connected() && s.client.last_error() != error_said) {
      error_said = s.client.last_error();
      s.say(fmt::format("broker {}: {}; trying again", s.config.broker.url, error_said));
    }
    if (s.config.idle_exit > 0 &&
        std::chrono::duration<double>(Clock::now() - s.last_message).count() > s.config.idle_exit)
      break;
  }
  return s.totals;
}

}  // namespace cbostm
