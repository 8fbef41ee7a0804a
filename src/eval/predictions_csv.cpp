// predictions.csv: RFC 4180 records, one observation per line, columns found by header name.
#include <cbostm/core/error.hpp>
#include <cbostm/eval/metrics.hpp>

#include "util/atomic_file.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace cbostm {
namespace {

struct Record {
  std::size_t line = 0;  // physical line the record starts on, 1-based
  std::vector<std::string> fields;
  bool blank = false;  // nothing but whitespace: skipped
};

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

// Splits the whole text into records. Quoted fields may hold commas, doubled quotes and line
// breaks; unquoted fields are trimmed of surrounding blanks so " open" and "open" are one label.
class Parser {
 public:
  Parser(std::string_view text, std::string file) : s_(text), file_(std::move(file)) {
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") s_.remove_prefix(3);  // UTF-8 byte order mark
  }

  std::optional<Record> next() {
    if (pos_ >= s_.size()) return std::nullopt;
    Record r;
    r.line = line_;
    bool any_quoted = false;
    for (;;) {
      bool quoted = false;
      std::string field = read_field(quoted);
      any_quoted = any_quoted || quoted;
      r.fields.push_back(quoted ? std::move(field) : trim(field));
      if (pos_ >= s_.size()) break;
      const char c = s_[pos_];
      if (c == ',') {
        ++pos_;
        continue;
      }
      end_of_line();  // c is '\r' or '\n'
      break;
    }
    r.blank = !any_quoted && r.fields.size() == 1 && r.fields[0].empty();
    return r;
  }

 private:
  void end_of_line() {
    if (s_[pos_] == '\r') ++pos_;
    if (pos_ < s_.size() && s_[pos_] == '\n') ++pos_;
    ++line_;
  }

  std::string read_field(bool& quoted) {
    std::string out;
    // Leading blanks before an opening quote are allowed and dropped.
    std::size_t p = pos_;
    while (p < s_.size() && (s_[p] == ' ' || s_[p] == '\t')) ++p;
    if (p < s_.size() && s_[p] == '"') {
      quoted = true;
      const std::size_t start_line = line_;
      pos_ = p + 1;
      for (;;) {
        if (pos_ >= s_.size()) {
          throw Error(fmt::format("{}: line {}: quoted field is never closed", file_, start_line));
        }
        const char c = s_[pos_++];
        if (c == '"') {
          if (pos_ < s_.size() && s_[pos_] == '"') {
            out += '"';
            ++pos_;
            continue;
          }
          break;
        }
        if (c == '\n') ++line_;
        out += c;
      }
      while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
      if (pos_ < s_.size() && s_[pos_] != ',' && s_[pos_] != '\r' && s_[pos_] != '\n') {
        throw Error(fmt::format("{}: line {}: unexpected '{}' after a closing quote", file_, line_, s_[pos_]));
      }
      return out;
    }
    while (pos_ < s_.size() && s_[pos_] != ',' && s_[pos_] != '\r' && s_[pos_] != '\n') out += s_[pos_++];
    return out;
  }

  std::string_view s_;
  std::string file_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path.string() + ": read failed");
  return ss.str();
}

std::string lower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

constexpr std::array<const char*, 6> kColumns = {"file", "object", "model", "truth", "predicted", "score"};
constexpr std::array<bool, 6> kRequired = {false, false, true, true, true, false};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos && trim(s) == s) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace

namespace {

// A field quoted in a message: its first 80 bytes, so that one line stays readable.
std::string excerpt_of(const std::string& field) {
  return field.size() <= 80 ? field : fmt::format("{}... ({} bytes)", field.substr(0, 80), field.size());
}

}  // namespace

std::vector<Prediction> read_predictions_csv(const std::filesystem::path& path, std::size_t max_labels) {
  const std::string file = path.string();
  const std::string text = read_all(path);
  Parser parser(text, file);

  std::optional<Record> header;
  while ((header = parser.next()) && header->blank) {
  }
  if (!header) throw Error(file + ": empty file, expected a header with columns model,truth,predicted");

  // Column of each known name in this file, or -1.
  std::array<long, kColumns.size()> column;
  column.fill(-1);
  for (std::size_t i = 0; i < header->fields.size(); ++i) {
    const std::string name = lower(header->fields[i]);
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      if (name != kColumns[k]) continue;
      if (column[k] >= 0) throw Error(fmt::format("{}: header: column '{}' appears twice", file, name));
      column[k] = static_cast<long>(i);
    }
  }
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    if (kRequired[k] && column[k] < 0) throw Error(fmt::format("{}: header: missing column '{}'", file, kColumns[k]));
  }

  const std::size_t n_fields = header->fields.size();
  std::vector<Prediction> out;
  std::map<std::string, std::set<std::string>> labels_of;  // per model, at most max_labels + 1 entries
  while (auto r = parser.next()) {
    if (r->blank) continue;
    if (r->fields.size() != n_fields) {
      throw Error(fmt::format("{}: line {}: expected {} fields, found {}", file, r->line, n_fields, r->fields.size()));
    }
    auto get = [&](std::size_t k) -> std::string {
      return column[k] < 0 ? std::string() : r->fields[static_cast<std::size_t>(column[k])];
    };
    Prediction p;
    p.file = get(0);
    p.object = get(1);
    p.model = get(2);
    p.truth = get(3);
    p.predicted = get(4);
    for (std::size_t k = 2; k <= 4; ++k) {
      if (get(k).empty()) throw Error(fmt::format("{}: line {}: empty '{}'", file, r->line, kColumns[k]));
    }
    if (const std::string score = get(5); !score.empty()) {
      double v = 0;
      const auto [end, ec] = std::from_chars(score.data(), score.data() + score.size(), v);
      if (ec != std::errc() || end != score.data() + score.size()) {
        throw Error(fmt::format("{}: line {}: score: '{}' is not a number", file, r->line, excerpt_of(score)));
      }
      p.score = v;
    }
    std::set<std::string>& labels = labels_of[p.model];
    labels.insert(p.truth);
    labels.insert(p.predicted);
    if (labels.size() > max_labels)
      throw Error(fmt::format("{}: line {}: model '{}' has more than {} distinct labels (truth and predicted); its "
                              "confusion matrix grows with their square. Give --max-labels N to allow more",
                              file, r->line, excerpt_of(p.model), max_labels));
    out.push_back(std::move(p));
  }
  return out;
}

void write_predictions_csv(const std::filesystem::path& path, const std::vector<Prediction>& predictions) {
  write_predictions_csv(path, predictions, {});
}

void write_predictions_csv(const std::filesystem::path& path, const std::vector<Prediction>& predictions,
                           const std::vector<PoseObservation>& poses) {
  std::map<std::string, const PoseObservation*> pose_of;
  for (const PoseObservation& o : poses) pose_of.emplace(o.file, &o);
  // Shortest text that reads back to the same double; empty for NaN.
  auto number = [](double v) { return std::isnan(v) ? std::string() : fmt::format("{}", v); };
  const bool sight = std::any_of(predictions.begin(), predictions.end(),
                                 [](const Prediction& p) { return !std::isnan(p.hidden_share); });
  const bool robots = std::any_of(predictions.begin(), predictions.end(), [](const Prediction& p) { return !p.robot.empty(); });
  std::string text = "file,object,model,truth,predicted,score";
  if (robots) text += ",robot";
  if (sight) text += ",seen_share,hidden_share";
  if (!poses.empty()) text += ",pose,pose_reason,fitness,angle_deg,position_error_m,rotation_error_deg,angle_error_deg";
  text += '\n';
  for (const Prediction& p : predictions) {
    text += csv_field(p.file) + ',' + csv_field(p.object) + ',' + csv_field(p.model) + ',' + csv_field(p.truth) +
            ',' + csv_field(p.predicted) + ',' + number(p.score);
    if (robots) text += ',' + csv_field(p.robot);
    if (sight) text += ',' + number(p.seen_share) + ',' + number(p.hidden_share);
    if (!poses.empty()) {
      const auto it = pose_of.find(p.file);
      if (it == pose_of.end()) {
        text += ",,,,,,,";
      } else {
        const PoseObservation& o = *it->second;
        text += fmt::format(",{},{},{},{},{},{},{}", o.estimated ? "yes" : "no", csv_field(o.reason), number(o.fitness),
                            number(o.angle_deg), number(o.position_m), number(o.rotation_deg), number(o.angle_error_deg));
      }
    }
    text += '\n';
  }
  write_file_atomically(path, text);
}

}  // namespace cbostm
