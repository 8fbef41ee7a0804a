#pragma once
// One MQTT connection over libmosquitto, driven by its owner's thread one step at a time: connects
// and reconnects (with a growing pause) by itself, logs in as BrokerOptions say, and hands the
// owner what arrives. The only file pair of the fleet that sees libmosquitto's API.
#include <cbostm/fleet/broker.hpp>

#include <chrono>
#include <functional>
#include <string>

struct mosquitto;

namespace cbostm::fleet_detail {

struct MqttHandlers {
  std::function<void()> connected;
  std::function<void()> disconnected;
  std::function<void(const std::string& topic, std::string payload)> message;
};

class MqttClient {
 public:
  // clean_session false: the broker keeps the subscriptions and QoS 1 messages of `client_id`
  // while it is away. Throws cbostm::Error for bad options (url, unreadable password file, TLS files).
  MqttClient(const BrokerOptions& options, const std::string& client_id, bool clean_session, MqttHandlers handlers);
  ~MqttClient();
  MqttClient(const MqttClient&) = delete;
  MqttClient& operator=(const MqttClient&) = delete;

  // Connects when due, moves bytes, runs the handlers; returns within about `timeout_ms`.
  void step(int timeout_ms);
  [[nodiscard]] bool connected() const { return state_ == State::connected; }
  // False when the message could not be queued (not connected, or too large).
  bool publish(const std::string& topic, const std::string& payload, int qos, bool retain);
  void subscribe(const std::string& topic, int qos);
  [[nodiscard]] const std::string& last_error() const { return last_error_; }
  [[nodiscard]] std::size_t connects() const { return connects_; }

  // libmosquitto's callbacks land here.
  void on_connect(int rc);
  void on_disconnect(int rc);
  void on_message(const char* topic, const void* payload, int length);

 private:
  enum class State { idle, connecting, connected };
  void lost(const std::string& why);
  ::mosquitto* m_ = nullptr;
  BrokerAddress address_;
  int keepalive_;
  MqttHandlers handlers_;
  State state_ = State::idle;
  bool tried_ = false;
  std::chrono::steady_clock::time_point next_try_{}, connect_started_{};
  double pause_ = 0.1;  // [s] before the next try; doubles up to 2 s
  std::string last_error_;
  std::size_t connects_ = 0;
};

}  // namespace cbostm::fleet_detail
