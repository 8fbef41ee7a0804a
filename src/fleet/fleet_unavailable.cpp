// A build without libmosquitto (CBOSTM_WITH_MQTT off): the fleet says so when asked to connect.
#include <cbostm/fleet/fleet_publisher.hpp>
#include <cbostm/fleet/fleet_server.hpp>

#include <cbostm/core/error.hpp>

namespace cbostm {

namespace {
[[noreturn]] void no_mqtt() {
  throw Error("this cbostm was built without MQTT (libmosquitto not found, or -DCBOSTM_WITH_MQTT=OFF): no fleet; "
              "install libmosquitto-dev (tools/install-deps.sh) and build again (docs/fleet.md)");
}
}  // namespace

struct FleetPublisher::Impl {};
FleetPublisher::FleetPublisher(PublisherConfig, const std::filesystem::path&) { no_mqtt(); }
FleetPublisher::~FleetPublisher() = default;
std::size_t FleetPublisher::wait_drained(double) { return 0; }
PublisherStatus FleetPublisher::status() const { return {}; }

struct FleetServer::Impl {};
FleetServer::FleetServer(ServerConfig, SemanticMap&, const Site*, std::function<void(const std::string&)>) { no_mqtt(); }
FleetServer::~FleetServer() = default;
ServerTotals FleetServer::run(const std::atomic<bool>&) { return {}; }

}  // namespace cbostm
