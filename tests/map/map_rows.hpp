#pragma once
// A direct look into a map database, as another program would have it (read-only, waiting for a
// writer): rows of a query with each row's columns joined by '|', or its first row. Empty when the
// map cannot be read (yet).
#include <sqlite3.h>

#include <filesystem>
#include <string>
#include <vector>

namespace cbostm::test {

inline std::vector<std::string> rows(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* c = nullptr;
  std::vector<std::string> out;
  if (sqlite3_open_v2(db.c_str(), &c, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(c, 5000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(c, sql.c_str(), -1, &s, nullptr) == SQLITE_OK)
      while (sqlite3_step(s) == SQLITE_ROW) {
        std::string row;
        for (int i = 0; i < sqlite3_column_count(s); ++i) {
          const auto* t = sqlite3_column_text(s, i);
          if (i) row += '|';
          row.append(t ? reinterpret_cast<const char*>(t) : "NULL");
        }
        out.push_back(row);
      }
    sqlite3_finalize(s);
  }
  sqlite3_close(c);
  return out;
}

inline std::string one(const std::filesystem::path& db, const std::string& sql) {
  const auto r = rows(db, sql);
  return r.empty() ? "" : r.front();
}

}  // namespace cbostm::test
