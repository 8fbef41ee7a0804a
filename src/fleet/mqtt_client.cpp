#include "fleet/mqtt_client.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>
#include <mosquitto.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

namespace cbostm::fleet_detail {
namespace {

MqttClient& client(void* obj) { return *static_cast<MqttClient*>(obj); }

extern "C" void connect_callback(mosquitto*, void* obj, int rc) { client(obj).on_connect(rc); }
extern "C" void disconnect_callback(mosquitto*, void* obj, int rc) { client(obj).on_disconnect(rc); }
extern "C" void message_callback(mosquitto*, void* obj, const mosquitto_message* m) {
  client(obj).on_message(m->topic, m->payload, m->payloadlen);
}

std::string password_from(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) throw Error(fmt::format("{}: cannot read the password (--password-file)", file));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

void check_file(const std::string& file, const char* option) {
  if (!file.empty() && !std::filesystem::is_regular_file(file))
    throw Error(fmt::format("{}: no such file ({})", file, option));
}

}  // namespace

MqttClient::MqttClient(const BrokerOptions& o, const std::string& client_id, bool clean_session, MqttHandlers handlers)
    : address_(parse_broker_url(o.url)), keepalive_(o.keepalive), handlers_(std::move(handlers)) {
  static std::once_flag init;
  std::call_once(init, [] { mosquitto_lib_init(); });
  m_ = mosquitto_new(client_id.c_str(), clean_session, this);
  if (!m_) throw Error(fmt::format("broker {}: cannot make an MQTT client '{}'", o.url, client_id));
  mosquitto_int_option(m_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  mosquitto_connect_callback_set(m_, connect_callback);
  mosquitto_disconnect_callback_set(m_, disconnect_callback);
  mosquitto_message_callback_set(m_, message_callback);
  if (!o.username.empty()) {
    const std::string password = o.password_file.empty() ? std::string() : password_from(o.password_file);
    mosquitto_username_pw_set(m_, o.username.c_str(), o.password_file.empty() ? nullptr : password.c_str());
  } else if (!o.password_file.empty()) {
    throw Error("--password-file needs --username");
  }
  check_file(o.tls_ca, "--tls-ca");
  check_file(o.tls_cert, "--tls-cert");
  check_file(o.tls_key, "--tls-key");
  if (o.tls_cert.empty() != o.tls_key.empty()) throw Error("--tls-cert and --tls-key go together");
  if (address_.tls || !o.tls_ca.empty()) {
    const int rc = mosquitto_tls_set(m_, o.tls_ca.empty() ? nullptr : o.tls_ca.c_str(),
                                     o.tls_ca.empty() ? "/etc/ssl/certs" : nullptr,
                                     o.tls_cert.empty() ? nullptr : o.tls_cert.c_str(),
                                     o.tls_key.empty() ? nullptr : o.tls_key.c_str(), nullptr);
    if (rc != MOSQ_ERR_SUCCESS) throw Error(fmt::format("broker {}: TLS: {}", o.url, mosquitto_strerror(rc)));
  }
}

MqttClient::~MqttClient() {
  handlers_ = {};  // the owner is going: nothing more for it
  if (state_ == State::connected) {
    mosquitto_disconnect(m_);
    mosquitto_loop(m_, 10, 1);  // sends the DISCONNECT
  }
  mosquitto_destroy(m_);
}

void MqttClient::lost(const std::string& why) {
  if (state_ == State::connected && handlers_.disconnected) handlers_.disconnected();
  state_ = State::idle;
  last_error_ = why;
  next_try_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                      std::chrono::duration<double>(pause_));
  pause_ = std::min(2.0, pause_ * 2);
}

void MqttClient::step(int timeout_ms) {
  const auto now = std::chrono::steady_clock::now();
  if (state_ == State::idle) {
    if (now < next_try_) {
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(next_try_ - now,
                                                                                  std::chrono::milliseconds(timeout_ms)));
      return;
    }
    const int rc = tried_ ? mosquitto_reconnect_async(m_)
                          : mosquitto_connect_async(m_, address_.host.c_str(), address_.port, keepalive_);
    tried_ = true;
    if (rc != MOSQ_ERR_SUCCESS) {
      lost(rc == MOSQ_ERR_ERRNO ? std::string(std::strerror(errno)) : mosquitto_strerror(rc));
      return;
    }
    state_ = State::connecting;
    connect_started_ = now;
  }
  if (state_ == State::connecting && now - connect_started_ > std::chrono::seconds(keepalive_)) {
    mosquitto_disconnect(m_);
    lost("no answer to CONNECT");
    return;
  }
  const int rc = mosquitto_loop(m_, timeout_ms, 1);
  if (rc != MOSQ_ERR_SUCCESS && state_ != State::idle)
    lost(rc == MOSQ_ERR_ERRNO ? std::string(std::strerror(errno)) : mosquitto_strerror(rc));
}

bool MqttClient::publish(const std::string& topic, const std::string& payload, int qos, bool retain) {
  if (state_ != State::connected) return false;
  const int rc = mosquitto_publish(m_, nullptr, topic.c_str(), static_cast<int>(payload.size()), payload.data(), qos, retain);
  return rc == MOSQ_ERR_SUCCESS;
}

void MqttClient::subscribe(const std::string& topic, int qos) { mosquitto_subscribe(m_, nullptr, topic.c_str(), qos); }

void MqttClient::on_connect(int rc) {
  if (rc != 0) {
    mosquitto_disconnect(m_);
    lost(fmt::format("broker refused the connection: {}", mosquitto_connack_string(rc)));
    return;
  }
  state_ = State::connected;
  pause_ = 0.1;
  ++connects_;
  if (handlers_.connected) handlers_.connected();
}

void MqttClient::on_disconnect(int rc) {
  if (state_ != State::idle) lost(rc == 0 ? "disconnected" : "connection lost");
}

void MqttClient::on_message(const char* topic, const void* payload, int length) {
  if (handlers_.message)
    handlers_.message(topic, std::string(static_cast<const char*>(payload), static_cast<std::size_t>(std::max(length, 0))));
}

}  // namespace cbostm::fleet_detail
