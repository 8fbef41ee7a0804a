#pragma once
// The fleet's message: one committed frame of one robot, its observations and alert events, as
// compact JSON (format and version rule in docs/fleet.md). A robot's map queues the body with the
// frame (SemanticMap::queue_frame_message); the publisher wraps it with the header when it sends.
#include <cstddef>
#include <cstdint>
#include <string>

namespace cbostm {

// A server reads only the version it knows; a new version is a new number, never a changed meaning.
inline constexpr int kFleetMessageVersion = 1;
// Larger payloads are refused unread (a frame of 100 objects is about 30 KB).
inline constexpr std::size_t kMaxFleetPayload = 256 * 1024;

// `{"v":1,"robot":R,"map":M,"seq":N,"base":B,<body>}`. `base`: the oldest seq the robot still
// keeps, which is where a server that has never heard of this map starts.
[[nodiscard]] std::string fleet_payload(const std::string& robot, const std::string& map_id, std::int64_t seq,
                                        std::int64_t base, const std::string& body);

}  // namespace cbostm
