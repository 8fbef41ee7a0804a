#pragma once
// The map's SQLite connection, shared by the files that implement SemanticMap (semantic_map.cpp,
// map_outbox.cpp, fleet_merge.cpp).
#include <cbostm/map/semantic_map.hpp>

#include "map/map_lock.hpp"

#include <sqlite3.h>

#include <optional>

namespace cbostm {

struct SemanticMap::Db {
  std::optional<map_detail::WriterLock> lock;  // released after the connection is closed
  sqlite3* conn = nullptr;
  ~Db() { sqlite3_close_v2(conn); }
};

}  // namespace cbostm
