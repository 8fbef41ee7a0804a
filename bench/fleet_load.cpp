// fleet_load: how many robots one `cboscan fleet serve` takes (docs/fleet.md#scale). Simulated
// robots, all in this one process on one MQTT connection, each send one frame's message a second
// (N observations, the keys and sizes of a real robot's) to the broker, in stages of more and more
// robots; the server's acknowledgements say how far it got. A stage it keeps up with ends with
// nothing waiting; past its capacity the backlog grows through the stage.
//
//   fleet_load --broker mqtt://127.0.0.1:PORT --prefix cbostm/v1/load --robots 50,100,200 --seconds 10
#include <cbostm/fleet/broker.hpp>
#include <cbostm/map/fleet_message.hpp>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <mosquitto.h>

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

std::mutex g_mutex;
std::map<std::string, std::int64_t> g_acked;  // robot -> highest seq acknowledged

extern "C" void on_message(mosquitto*, void*, const mosquitto_message* m) {
  const std::string topic = m->topic, payload(static_cast<const char*>(m->payload), static_cast<std::size_t>(m->payloadlen));
  const auto at = payload.find("\"seq\":");
  const auto slash = topic.rfind('/'), before = topic.rfind('/', slash - 1);
  if (at == std::string::npos || slash == std::string::npos || before == std::string::npos) return;
  const std::lock_guard<std::mutex> lock(g_mutex);
  auto& a = g_acked[topic.substr(before + 1, slash - before - 1)];
  a = std::max<std::int64_t>(a, std::stoll(payload.substr(at + 6)));
}

// One frame of `robot` showing `objects` objects, as a robot's outbox holds it.
std::string body(const std::string& robot, std::int64_t seq, int objects, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double stamp = 1767614400.0 + static_cast<double>(seq);
  std::string out = fmt::format(R"("f":{{"path":"/var/lib/cbostm/{}/frames/{:06d}.pcd","t":{},"r":"{}"}},"obs":[)", robot,
                                seq, stamp, robot);
  for (int i = 0; i < objects; ++i)
    out += fmt::format(R"({}{{"id":{},"m":"door","o":"door_{}","l":"closed","s":"closed","sc":{},"ru":"open_22.5",)"
                       R"("rs":{},"n":{},"vs":{},"vh":{}}})",
                       i ? "," : "", seq * objects + i, i, u(rng), u(rng), 3000 + static_cast<int>(u(rng) * 5000), u(rng),
                       u(rng));
  return out + "]";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Feed simulated robots' fleet messages to a broker and a cboscan fleet serve until it falls behind");
  std::string url, prefix = "cbostm/v1/load";
  std::vector<int> stages = {50, 100, 200};
  double seconds = 10;
  int objects = 6;
  app.add_option("--broker", url, "mqtt://HOST:PORT")->required();
  app.add_option("--prefix", prefix, "Topic prefix the server listens under")->capture_default_str();
  app.add_option("--robots", stages, "Robots of each stage, e.g. 50,100,200")->delimiter(',');
  app.add_option("--seconds", seconds, "Length of each stage")->capture_default_str();
  app.add_option("--objects", objects, "Observations per frame")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const cbostm::BrokerAddress address = cbostm::parse_broker_url(url);
  mosquitto_lib_init();
  mosquitto* m = mosquitto_new("cbostm-fleet-load", true, nullptr);
  mosquitto_max_inflight_messages_set(m, 0);  // QoS 1 without a window: the feeder never waits
  mosquitto_message_callback_set(m, on_message);
  if (mosquitto_connect(m, address.host.c_str(), address.port, 30) != MOSQ_ERR_SUCCESS) {
    fmt::print(stderr, "fleet_load: cannot connect to {}\n", url);
    return 1;
  }
  mosquitto_subscribe(m, nullptr, (prefix + "/+/ack").c_str(), 1);
  mosquitto_loop_start(m);
  std::mt19937 rng(1);
  std::size_t bytes = 0, messages = 0;
  fmt::print("robots  offered msg/s  merged msg/s  waiting at end  drained after  bytes/message\n");
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const int n = stages[s];
    std::vector<std::string> robots;
    for (int i = 0; i < n; ++i) robots.push_back(fmt::format("s{}r{}", s, i));
    const auto acked_sum = [&] {
      const std::lock_guard<std::mutex> lock(g_mutex);
      std::int64_t sum = 0;
      for (const auto& r : robots)
        if (const auto it = g_acked.find(r); it != g_acked.end()) sum += it->second;
      return sum;
    };
    const auto t0 = Clock::now();
    std::int64_t sent = 0;
    const int ticks = static_cast<int>(seconds);
    for (int tick = 1; tick <= ticks; ++tick) {
      for (int i = 0; i < n; ++i) {
        const std::string payload = cbostm::fleet_payload(robots[static_cast<std::size_t>(i)], "load", tick, 1,
                                                          body(robots[static_cast<std::size_t>(i)], tick, objects, rng));
        mosquitto_publish(m, nullptr, cbostm::frames_topic(prefix, robots[static_cast<std::size_t>(i)]).c_str(),
                          static_cast<int>(payload.size()), payload.data(), 1, false);
        bytes += payload.size();
        ++messages;
        ++sent;
        // Spread over the second, as robots' frames are.
        std::this_thread::sleep_until(t0 + std::chrono::microseconds(static_cast<long>(
                                                 ((tick - 1) + (i + 1.0) / n) * 1e6)));
      }
    }
    const std::int64_t merged_in_stage = acked_sum();
    const auto end = Clock::now();
    const std::int64_t waiting = sent - merged_in_stage;
    while (acked_sum() < sent && Clock::now() - end < std::chrono::seconds(30))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const double drained = std::chrono::duration<double>(Clock::now() - end).count();
    const double elapsed = std::chrono::duration<double>(end - t0).count();
    fmt::print("{:>6}  {:>13.0f}  {:>12.0f}  {:>14}  {:>11.2f} s  {:>13.0f}\n", n, static_cast<double>(sent) / elapsed,
               static_cast<double>(merged_in_stage) / elapsed, waiting, drained,
               static_cast<double>(bytes) / static_cast<double>(messages));
    std::fflush(stdout);
  }
  mosquitto_disconnect(m);
  mosquitto_loop_stop(m, false);
  mosquitto_destroy(m);
  return 0;
}
