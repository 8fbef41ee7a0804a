#include <cbostm/fleet/fleet_publisher.hpp>

#include "fleet/mqtt_client.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/map/fleet_message.hpp>
#include <cbostm/map/map_outbox.hpp>

#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <regex>
#include <thread>

namespace cbostm {

using Clock = std::chrono::steady_clock;

struct FleetPublisher::Impl {
  PublisherConfig config;
  MapOutbox outbox;
  std::string map_id;
  fleet_detail::MqttClient client;
  std::string topic, acks;

  // Only the thread touches these; status() reads the copy under `mutex`.
  std::int64_t acked = -1;      // -1: not known yet (the outbox was empty)
  std::int64_t next_send = 0;   // the last seq published in this pass
  std::int64_t heard = -1;      // the highest ack heard, for the thread to act on
  Clock::time_point progress;   // the last ack that moved, or start of the window
  PublisherStatus counters;

  mutable std::mutex mutex;
  PublisherStatus shared;
  std::atomic<bool> stop{false};
  std::thread thread;

  Impl(PublisherConfig c, const std::filesystem::path& map)
      : config(std::move(c)), outbox(map), map_id(outbox.map_id()),
        client(config.broker, config.broker.client_id.empty() ? "cbostm-robot-" + config.robot : config.broker.client_id,
               true, {[this] { connected(); }, {}, [this](const std::string& t, std::string p) { message(t, p); }}),
        topic(frames_topic(config.topic_prefix, config.robot)), acks(ack_topic(config.topic_prefix, config.robot)) {
    if (config.robot.empty()) throw Error("fleet: the robot needs a name (--robot)");
    if (config.window == 0) throw Error("fleet: the window must hold at least one message");
  }

  void connected() {
    client.subscribe(acks, 1);
    next_send = std::max<std::int64_t>(acked, 0);  // everything not acknowledged, again, in order
    progress = Clock::now();
  }

  // {"v":1,"map":"ID","seq":N}: acknowledgements of another map of this robot are not ours.
  void message(const std::string& t, const std::string& payload) {
    static const std::regex re(R"re(\{"v":1,"map":"([^"]*)","seq":(\d+)\})re");
    std::smatch m;
    if (t != acks || !std::regex_match(payload, m, re) || m[1] != map_id) return;
    heard = std::max<std::int64_t>(heard, std::stoll(m[2]));
  }

  void pump() {
    if (acked < 0) {
      if (const std::int64_t first = outbox.first(); first > 0) acked = next_send = first - 1;
    }
    if (heard > acked && acked >= 0) {
      acked = heard;
      next_send = std::max(next_send, acked);
      outbox.acknowledge(acked);
      progress = Clock::now();
    }
    if (!client.connected() || acked < 0) return;
    const double since = std::chrono::duration<double>(Clock::now() - progress).count();
    if (next_send > acked && since > config.ack_timeout) {
      next_send = acked;  // go back N: the server takes only the next seq it expects
      progress = Clock::now();
      ++counters.resends;
    }
    const auto in_flight = static_cast<std::size_t>(next_send - acked);
    if (in_flight >= config.window) return;
    if (in_flight == 0) progress = Clock::now();
    for (const OutboxMessage& msg : outbox.after(next_send, config.window - in_flight)) {
      if (!client.publish(topic, fleet_payload(config.robot, map_id, msg.seq, acked + 1, msg.body), 1, false)) break;
      next_send = msg.seq;
      ++counters.published;
    }
  }

  void run() {
    while (!stop) {
      try {
        client.step(20);
        pump();
      } catch (const std::exception& e) {
        counters.last_error = e.what();  // the map busy for too long: try again
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      PublisherStatus s = counters;
      s.connected = client.connected();
      s.connects = client.connects();
      if (s.last_error.empty()) s.last_error = client.last_error();
      s.acked = std::max<std::int64_t>(acked, 0);
      try {
        s.waiting = outbox.size();
      } catch (const std::exception&) {
        s.waiting = shared.waiting;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      shared = s;
    }
  }
};

FleetPublisher::FleetPublisher(PublisherConfig config, const std::filesystem::path& map)
    : impl_(std::make_unique<Impl>(std::move(config), map)) {
  impl_->shared.waiting = impl_->outbox.size();
  impl_->thread = std::thread([this] { impl_->run(); });
}

FleetPublisher::~FleetPublisher() {
  impl_->stop = true;
  impl_->thread.join();
}

std::size_t FleetPublisher::wait_drained(double seconds) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  for (;;) {
    const std::size_t waiting = status().waiting;
    if (waiting == 0 || Clock::now() >= deadline) return waiting;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

PublisherStatus FleetPublisher::status() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->shared;
}

}  // namespace cbostm
