#include <cbostm/fleet/broker.hpp>

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <charconv>

namespace cbostm {

BrokerAddress parse_broker_url(const std::string& url) {
  BrokerAddress a;
  std::string rest;
  if (url.rfind("mqtt://", 0) == 0) {
    rest = url.substr(7);
  } else if (url.rfind("mqtts://", 0) == 0) {
    rest = url.substr(8);
    a.tls = true;
    a.port = 8883;
  } else {
    throw Error(fmt::format("broker '{}': not mqtt://HOST[:PORT] or mqtts://HOST[:PORT]", url));
  }
  if (!rest.empty() && rest.back() == '/') rest.pop_back();
  const auto colon = rest.rfind(':');
  a.host = rest.substr(0, colon);
  if (colon != std::string::npos) {
    const std::string port = rest.substr(colon + 1);
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), a.port);
    if (ec != std::errc() || end != port.data() + port.size() || a.port < 1 || a.port > 65535)
      throw Error(fmt::format("broker '{}': port '{}' is not 1-65535", url, port));
  }
  if (a.host.empty() || a.host.find_first_of("/@") != std::string::npos)
    throw Error(fmt::format("broker '{}': no host (mqtt://HOST[:PORT]; the user goes in --username)", url));
  return a;
}

bool mqtt_available() {
#ifdef CBOSTM_WITH_MQTT
  return true;
#else
  return false;
#endif
}

std::string default_topic_prefix(const std::string& site_name) { return "cbostm/v1/" + site_name; }

std::string frames_topic(const std::string& prefix, const std::string& robot) { return prefix + "/" + robot + "/frames"; }

std::string ack_topic(const std::string& prefix, const std::string& robot) { return prefix + "/" + robot + "/ack"; }

std::string robot_of_frames_topic(const std::string& prefix, const std::string& topic) {
  const std::string head = prefix + "/", tail = "/frames";
  if (topic.size() <= head.size() + tail.size() || topic.compare(0, head.size(), head) != 0 ||
      topic.compare(topic.size() - tail.size(), tail.size(), tail) != 0)
    return {};
  const std::string robot = topic.substr(head.size(), topic.size() - head.size() - tail.size());
  return robot.find('/') == std::string::npos ? robot : std::string();
}

}  // namespace cbostm
