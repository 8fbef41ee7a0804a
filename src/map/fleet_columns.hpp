#pragma once
// Which columns of a frame and of its observations a fleet message carries, under which key: the
// one table both the robot's encoder and the central map's merge read, so they cannot drift.
#include <array>

namespace cbostm::map_detail {

enum class ColumnType { text, real, integer };

struct FleetColumn {
  const char* column;
  const char* key;
  ColumnType type;
  bool nullable = false;  // NULL is sent as an absent key; absent text is '', an absent integer 0
};

// An observation's frame_id, stamp and robot are its frame's.
inline constexpr std::array<FleetColumn, 5> kFleetFrameColumns = {{
    {"path", "path", ColumnType::text},
    {"stamp", "t", ColumnType::real},
    {"robot", "r", ColumnType::text},
    {"status", "st", ColumnType::text},
    {"reason", "why", ColumnType::text},
}};

inline constexpr std::array<FleetColumn, 21> kFleetObservationColumns = {{
    {"object_id", "o", ColumnType::text},
    {"label", "l", ColumnType::text},
    {"state", "s", ColumnType::text},
    {"score", "sc", ColumnType::real},
    {"runner_up", "ru", ColumnType::text},
    {"runner_up_score", "rs", ColumnType::real},
    {"rejected", "rj", ColumnType::integer},
    {"points", "n", ColumnType::integer},
    {"truth", "tr", ColumnType::text},
    {"x", "x", ColumnType::real, true},
    {"y", "y", ColumnType::real, true},
    {"z", "z", ColumnType::real, true},
    {"roll", "ro", ColumnType::real, true},
    {"pitch", "pi", ColumnType::real, true},
    {"yaw", "ya", ColumnType::real, true},
    {"fitness", "fi", ColumnType::real, true},
    {"rmse", "rm", ColumnType::real, true},
    {"angle_deg", "an", ColumnType::real, true},
    {"seen_share", "vs", ColumnType::real, true},
    {"hidden_share", "vh", ColumnType::real, true},
    {"blocker_depth", "vb", ColumnType::real, true},
}};

}  // namespace cbostm::map_detail
