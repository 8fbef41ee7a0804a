#include "fault_proxy.hpp"

#include <cmath>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <list>
#include <random>
#include <stdexcept>

namespace cbostm::test {
namespace {

using Clock = std::chrono::steady_clock;

sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

struct Chunk {
  Clock::time_point due;
  std::string bytes;
};

// One client's connection and the proxy's own to the broker.
struct Link {
  int client = -1, server = -1;
  std::deque<Chunk> up, down;  // client -> broker, broker -> client
  long budget = -1;            // bytes left before the cut; -1: never cut
  bool dead = false;
  ~Link() {
    if (client >= 0) ::close(client);
    if (server >= 0) ::close(server);
  }
};

// Reads what `from` has into `queue`, due after `delay` and after the chunk before it has gone
// through at `rate`; false when it closed.
bool take(int from, std::deque<Chunk>& queue, double delay, double rate) {
  char buf[16384];
  const ssize_t n = ::recv(from, buf, rate > 0 ? std::min<std::size_t>(sizeof buf, 512) : sizeof buf, MSG_DONTWAIT);
  if (n == 0) return false;
  if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK;
  Clock::time_point due = Clock::now() + std::chrono::microseconds(static_cast<long>(delay * 1e6));
  if (rate > 0) {
    if (!queue.empty()) due = std::max(due, queue.back().due);
    due += std::chrono::microseconds(static_cast<long>(static_cast<double>(n) / rate * 1e6));
  }
  queue.push_back({due, std::string(buf, static_cast<std::size_t>(n))});
  return true;
}

// Writes the due chunks of `queue` to `to`, cutting the link when its budget runs out.
bool give(int to, std::deque<Chunk>& queue, Link& link, std::atomic<std::size_t>& cuts) {
  while (!queue.empty() && queue.front().due <= Clock::now()) {
    std::string& b = queue.front().bytes;
    std::size_t n = b.size();
    bool cut = false;
    if (link.budget >= 0 && static_cast<long>(n) >= link.budget) {
      n = static_cast<std::size_t>(link.budget);
      cut = true;
    }
    if (n > 0 && ::send(to, b.data(), n, MSG_NOSIGNAL) != static_cast<ssize_t>(n)) return false;
    if (cut) {
      ++cuts;
      return false;
    }
    if (link.budget >= 0) link.budget -= static_cast<long>(n);
    queue.pop_front();
  }
  return true;
}

}  // namespace

FaultProxy::FaultProxy(int target_port, FaultPlan plan) : target_port_(target_port), plan_(plan) {
  listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
  const int one = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a = loopback(0);
  if (::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listener_, 64) != 0)
    throw std::runtime_error("fault proxy: cannot listen");
  socklen_t len = sizeof a;
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  thread_ = std::thread([this] { run(); });
}

FaultProxy::~FaultProxy() {
  stop_ = true;
  thread_.join();
  ::close(listener_);
}

void FaultProxy::set_plan(const FaultPlan& plan) {
  const std::lock_guard<std::mutex> lock(mutex_);
  plan_ = plan;
}

void FaultProxy::run() {
  std::list<Link> links;
  std::mt19937_64 rng;
  std::uint64_t seeded = 0;
  while (!stop_) {
    FaultPlan plan;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      plan = plan_;
    }
    if (plan.seed != seeded) rng.seed(seeded = plan.seed);
    std::vector<pollfd> fds{{listener_, POLLIN, 0}};
    for (const Link& l : links) {
      fds.push_back({l.client, POLLIN, 0});
      fds.push_back({l.server, POLLIN, 0});
    }
    ::poll(fds.data(), fds.size(), 5);
    if (fds[0].revents & POLLIN) {
      const int c = ::accept(listener_, nullptr, nullptr);
      if (c >= 0) {
        ++accepted_;
        Link& l = links.emplace_back();
        l.client = c;
        l.server = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in t = loopback(target_port_);
        if (plan.down || ::connect(l.server, reinterpret_cast<sockaddr*>(&t), sizeof t) != 0) l.dead = true;
        // Spaced, not drawn: exactly the share of connections is cut (the first one among them),
        // so that a run with few connections still has its cuts; where, in bytes, is drawn.
        const double i = static_cast<double>(accepted_ - 1), keep = 1.0 - plan.cut_share;
        if (plan.cut_share > 0 && std::floor(i * plan.cut_share + keep) < std::floor((i + 1) * plan.cut_share + keep))
          l.budget = std::uniform_int_distribution<long>(1, static_cast<long>(plan.cut_after_max))(rng);
      }
    }
    for (Link& l : links) {
      if (plan.down) l.dead = true;
      if (l.dead) continue;
      if (!take(l.client, l.up, plan.delay, plan.rate) || !take(l.server, l.down, plan.delay, plan.rate)) l.dead = true;
      if (!give(l.server, l.up, l, cuts_) || !give(l.client, l.down, l, cuts_)) l.dead = true;
    }
    links.remove_if([](const Link& l) { return l.dead; });
  }
}

}  // namespace cbostm::test
