#pragma once
// The map's schema, version by version. Version N is reached from N-1 by kMigrations[N-1]; a new
// version adds a step, never edits an old one, so every map ever written can be brought forward.
#include <sqlite3.h>

#include <filesystem>

namespace cbostm::map_detail {

// Brings the database to the newest version in one transaction. Throws cbostm::Error for a
// database newer than this build knows.
void migrate(sqlite3* db, const std::filesystem::path& file);
[[nodiscard]] int user_version(sqlite3* db, const std::filesystem::path& file);
[[nodiscard]] int latest_schema_version();

}  // namespace cbostm::map_detail
