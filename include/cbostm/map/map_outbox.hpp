#pragma once
// A robot's outbox, read and trimmed by the publisher beside the patrol that fills it: its own
// connection to the map (WAL: reading never blocks the patrol), for use from one thread.
#include <cbostm/map/semantic_map.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

namespace cbostm {

class MapOutbox {
 public:
  // The map must exist at schema version 5 or later (a SemanticMap opened for writing made it so).
  explicit MapOutbox(const std::filesystem::path& map);
  ~MapOutbox();
  MapOutbox(const MapOutbox&) = delete;
  MapOutbox& operator=(const MapOutbox&) = delete;

  // Messages with seq > `seq`, in seq order, at most `limit`.
  [[nodiscard]] std::vector<OutboxMessage> after(std::int64_t seq, std::size_t limit) const;
  [[nodiscard]] std::int64_t first() const;  // the lowest seq waiting; 0 when empty
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::string map_id() const;
  // The server has merged everything up to `seq`: those messages are forgotten.
  void acknowledge(std::int64_t seq);

 private:
  struct Db;
  std::filesystem::path path_;
  std::unique_ptr<Db> db_;
};

}  // namespace cbostm
