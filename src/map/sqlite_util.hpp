#pragma once
// A thin RAII layer over the SQLite C API for the semantic map: prepared statements that bind and
// read by column index, and errors that name the database file.
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cbostm::map_detail {

[[noreturn]] void fail(sqlite3* db, const std::filesystem::path& file, std::string_view what);
void exec(sqlite3* db, const std::filesystem::path& file, const char* sql);

class Statement {
 public:
  Statement(sqlite3* db, const std::filesystem::path& file, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Binding starts over after reset(); indexes are 1-based as in SQLite.
  Statement& bind(int i, double v);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, const std::string& v);
  Statement& bind(int i, const std::optional<double>& v);
  Statement& bind_null(int i);
  // True while there is a row to read; false when done. Throws cbostm::Error on failure.
  bool step();
  // Runs a statement that returns no rows, then resets it.
  void run();
  void reset();

  // Columns are 0-based as in SQLite.
  [[nodiscard]] bool is_null(int c) const;
  [[nodiscard]] double real(int c) const;
  [[nodiscard]] std::int64_t int64(int c) const;
  [[nodiscard]] std::string text(int c) const;
  [[nodiscard]] std::optional<double> opt_real(int c) const;

 private:
  sqlite3* db_;
  const std::filesystem::path& file_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace cbostm::map_detail
