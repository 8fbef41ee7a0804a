#include "map/sqlite_util.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

namespace cbostm::map_detail {

void fail(sqlite3* db, const std::filesystem::path& file, std::string_view what) {
  throw Error(fmt::format("{}: {}: {}", file.string(), what, db ? sqlite3_errmsg(db) : "cannot open"));
}

void exec(sqlite3* db, const std::filesystem::path& file, const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string m = message ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    throw Error(fmt::format("{}: {}", file.string(), m));
  }
}

Statement::Statement(sqlite3* db, const std::filesystem::path& file, const char* sql) : db_(db), file_(file) {
  if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail(db, file, "preparing a query");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int i, double v) {
  if (sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) fail(db_, file_, "binding a value");
  return *this;
}
Statement& Statement::bind(int i, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) fail(db_, file_, "binding a value");
  return *this;
}
Statement& Statement::bind(int i, const std::string& v) {
  if (sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    fail(db_, file_, "binding a value");
  return *this;
}
Statement& Statement::bind(int i, const std::optional<double>& v) { return v ? bind(i, *v) : bind_null(i); }
Statement& Statement::bind_null(int i) {
  if (sqlite3_bind_null(stmt_, i) != SQLITE_OK) fail(db_, file_, "binding a value");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, file_, "query");
}

void Statement::run() {
  try {
    while (step()) {
    }
  } catch (...) {
    reset();
    throw;
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
double Statement::real(int c) const { return sqlite3_column_double(stmt_, c); }
std::int64_t Statement::int64(int c) const { return sqlite3_column_int64(stmt_, c); }
std::string Statement::text(int c) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, c));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c))) : std::string();
}
std::optional<double> Statement::opt_real(int c) const {
  if (is_null(c)) return std::nullopt;
  return real(c);
}

}  // namespace cbostm::map_detail
