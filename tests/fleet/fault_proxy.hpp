#pragma once
// A TCP proxy on 127.0.0.1 between MQTT clients and the broker, that breaks the link as a site's
// Wi-Fi does: refuses connections (the link is down), cuts a share of them after a random number of
// bytes (mid-message), holds every chunk for a while (latency), lets bytes through at a given rate (a
// thin link). One thread; the plan can change while it runs.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace cbostm::test {

struct FaultPlan {
  bool down = false;           // new and open connections are closed at once
  double cut_share = 0.0;      // of the connections accepted (evenly spaced, the first among them), cut after 1..cut_after_max bytes
  std::size_t cut_after_max = 2048;
  double delay = 0.0;          // [s] each chunk is held in each direction
  std::uint64_t seed = 1;
  double rate = 0.0;           // [bytes/s] in each direction of each connection; 0: as fast as it goes
};

class FaultProxy {
 public:
  FaultProxy(int target_port, FaultPlan plan);
  ~FaultProxy();
  FaultProxy(const FaultProxy&) = delete;
  FaultProxy& operator=(const FaultProxy&) = delete;

  void set_plan(const FaultPlan& plan);
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] std::string url() const { return "mqtt://127.0.0.1:" + std::to_string(port_); }
  [[nodiscard]] std::size_t accepted() const { return accepted_; }
  [[nodiscard]] std::size_t cuts() const { return cuts_; }

 private:
  void run();
  int target_port_;
  int listener_ = -1;
  int port_ = 0;
  std::mutex mutex_;
  FaultPlan plan_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> accepted_{0}, cuts_{0};
  std::thread thread_;
};

}  // namespace cbostm::test
