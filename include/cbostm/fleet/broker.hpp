#pragma once
// Where the fleet's MQTT broker is and how to log in to it, and the topics robots and server use
// (docs/fleet.md): PREFIX/ROBOT/frames carries a robot's messages, PREFIX/ROBOT/ack the server's
// acknowledgement (retained: a robot that reconnects learns it at once).
#include <string>

namespace cbostm {

struct BrokerOptions {
  std::string url;            // mqtt://HOST[:PORT] (1883) or mqtts://HOST[:PORT] (8883, TLS)
  std::string tls_ca;         // CA file; TLS on. mqtts:// without it trusts the system's CAs
  std::string tls_cert;       // client certificate and key, for a broker that asks for them
  std::string tls_key;
  std::string username;
  std::string password_file;  // its first line is the password (never on the command line)
  std::string client_id;      // empty: the role's default
  int keepalive = 10;         // [s] a silent link is found dead after 1.5 times this
};

struct BrokerAddress {
  std::string host;
  int port = 1883;
  bool tls = false;
};

// Throws cbostm::Error naming the url for anything but mqtt:// or mqtts://HOST[:PORT].
[[nodiscard]] BrokerAddress parse_broker_url(const std::string& url);
// False in a build without libmosquitto (CBOSTM_WITH_MQTT off).
[[nodiscard]] bool mqtt_available();

// "cbostm/v1/" + the site's name (its file's stem), the default prefix of a site's topics.
[[nodiscard]] std::string default_topic_prefix(const std::string& site_name);
[[nodiscard]] std::string frames_topic(const std::string& prefix, const std::string& robot);
[[nodiscard]] std::string ack_topic(const std::string& prefix, const std::string& robot);
// The robot of PREFIX/ROBOT/frames; empty for any other topic.
[[nodiscard]] std::string robot_of_frames_topic(const std::string& prefix, const std::string& topic);

}  // namespace cbostm
