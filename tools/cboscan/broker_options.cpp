#include "broker_options.hpp"

#include <filesystem>

namespace cboscan {

void add_broker_options(CLI::App& cmd, BrokerCli& o) {
  cmd.add_option("--tls-ca", o.broker.tls_ca, "CA certificate file of the broker (TLS on; mqtts:// without it: the system's CAs)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--tls-cert", o.broker.tls_cert, "Client certificate file, for a broker that asks for one")
      ->check(CLI::ExistingFile);
  cmd.add_option("--tls-key", o.broker.tls_key, "Client key file (with --tls-cert)")->check(CLI::ExistingFile);
  cmd.add_option("--username", o.broker.username, "User name on the broker");
  cmd.add_option("--password-file", o.broker.password_file, "File whose first line is the password (with --username)")
      ->check(CLI::ExistingFile);
  cmd.add_option("--mqtt-client-id", o.broker.client_id, "MQTT client id (default: cbostm-robot-ROBOT, cbostm-fleet-server-PREFIX)");
  cmd.add_option("--topic-prefix", o.topic_prefix, "Topics under PREFIX/ROBOT/ (default: cbostm/v1/<site file's name>)");
}

std::string topic_prefix(const BrokerCli& o, const std::string& site_path) {
  if (!o.topic_prefix.empty()) return o.topic_prefix;
  return cbostm::default_topic_prefix(std::filesystem::path(site_path).stem().string());
}

}  // namespace cboscan
