#pragma once
// A real Mosquitto broker for a test: started on 127.0.0.1 on a free port with a config of its own
// in the test's directory (anonymous, no persistence: a restart loses what it held, as a broker
// that lost power would), stopped by the destructor. stop() and start() keep the port.
#include <filesystem>
#include <string>

namespace cbostm::test {

// A TCP port on 127.0.0.1 nothing listens on now.
[[nodiscard]] int free_port();

class MosquittoBroker {
 public:
  // `security`: the config lines of a broker a site would run (TLS files, password_file,
  // allow_anonymous false); empty: anonymous, plain TCP.
  explicit MosquittoBroker(const std::filesystem::path& dir, const std::string& security = "");
  ~MosquittoBroker();
  MosquittoBroker(const MosquittoBroker&) = delete;
  MosquittoBroker& operator=(const MosquittoBroker&) = delete;

  void start();  // returns once it accepts connections (fails the test after 5 s)
  void stop();   // SIGTERM, and waits for it
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] std::string url() const { return "mqtt://127.0.0.1:" + std::to_string(port_); }

 private:
  std::filesystem::path dir_;
  int port_;
  int pid_ = -1;
};

// True once something accepts a TCP connection on 127.0.0.1:port (tries for `seconds`).
bool wait_for_port(int port, double seconds);

}  // namespace cbostm::test
