#pragma once
// The options `patrol --publish` and `fleet serve` share to reach a site's MQTT broker.
#include <cbostm/fleet/broker.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace cboscan {

struct BrokerCli {
  cbostm::BrokerOptions broker;
  std::string topic_prefix;
};

// --tls-ca, --tls-cert, --tls-key, --username, --password-file, --mqtt-client-id, --topic-prefix
// (the broker's url itself is each command's own option).
void add_broker_options(CLI::App& cmd, BrokerCli& o);
// --topic-prefix, else cbostm/v1/<the site file's stem>.
[[nodiscard]] std::string topic_prefix(const BrokerCli& o, const std::string& site_path);

}  // namespace cboscan
