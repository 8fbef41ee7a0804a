#include "match/yaml_util.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <system_error>

namespace cbostm::yaml {

YAML::Node load_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(fmt::format("{}: no such file", path.string()));
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot open for reading", path.string()));
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: YAML syntax: {}", path.string(), e.mark.line + 1, excerpt(e.msg)));
  }
  reject_duplicate_keys(root, path);
  return root;
}

void reject_duplicate_keys(const YAML::Node& root, const std::filesystem::path& file) {
  // Iterative, and bounded: aliases let a small file name the same node many times over.
  constexpr std::size_t kMaxVisits = std::size_t{1} << 22;
  std::vector<YAML::Node> todo = {root};
  std::size_t visits = 0;
  while (!todo.empty()) {
    const YAML::Node node = todo.back();
    todo.pop_back();
    if (++visits > kMaxVisits)
      throw Error(fmt::format("{}: more than {} YAML nodes (aliases nested too deep?)", file.string(), kMaxVisits));
    if (node.IsSequence()) {
      for (const auto& e : node) todo.push_back(e);
    } else if (node.IsMap()) {
      std::map<std::string, int> seen;  // key -> line of its first appearance
      for (const auto& kv : node) {
        if (kv.first.IsScalar()) {
          const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
          if (!fresh)
            throw Error(fmt::format("{}:{}: {}: key given twice in one map (first on line {}); remove one",
                                    file.string(), kv.first.Mark().line + 1, excerpt(kv.first.Scalar()), it->second));
        }
        todo.push_back(kv.second);
      }
    }
  }
}

std::string excerpt(std::string_view value) {
  constexpr std::size_t kMax = 80;
  if (value.size() <= kMax) return std::string(value);
  std::size_t cut = kMax;
  while (cut > 0 && (static_cast<unsigned char>(value[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  return fmt::format("{}\u2026 ({} bytes)", value.substr(0, cut), value.size());
}

void Reader::fail(const YAML::Node& at, std::string_view key, std::string_view what) const {
  const int l = at.IsDefined() ? line(at) : 0;
  if (l > 0) throw Error(fmt::format("{}:{}: {}: {}", file_.string(), l, excerpt(key), what));
  throw Error(fmt::format("{}: {}: {}", file_.string(), excerpt(key), what));
}

void Reader::expect_map(const YAML::Node& map, std::string_view what,
                        std::initializer_list<std::string_view> allowed) const {
  if (!map.IsMap()) fail(map, what, "expected a map of keys");
  for (const auto& kv : map) {
    const std::string k = kv.first.Scalar();
    bool known = false;
    for (auto a : allowed) known = known || a == k;
    if (!known) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, k, fmt::format("unknown key in {} (allowed: {})", what, list));
    }
  }
}

YAML::Node Reader::required(const YAML::Node& map, std::string_view key) const {
  const YAML::Node n = map[std::string(key)];
  if (!n.IsDefined() || n.IsNull()) fail(map, key, "missing (required)");
  return n;
}

std::string Reader::as_string(const YAML::Node& node, std::string_view key) const {
  if (!node.IsScalar()) fail(node, key, "expected a string");
  return node.Scalar();
}

double Reader::as_number(const YAML::Node& node, std::string_view key) const {
  if (!node.IsScalar()) fail(node, key, "expected a number");
  const std::string& s = node.Scalar();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
    fail(node, key, fmt::format("expected a number, found '{}'", excerpt(s)));
  return v;
}

long Reader::as_integer(const YAML::Node& node, std::string_view key) const {
  if (!node.IsScalar()) fail(node, key, "expected a whole number");
  const std::string& s = node.Scalar();
  long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    fail(node, key, fmt::format("expected a whole number, found '{}'", excerpt(s)));
  return v;
}

std::string Reader::string(const YAML::Node& map, std::string_view key) const {
  return as_string(required(map, key), key);
}
double Reader::number(const YAML::Node& map, std::string_view key) const { return as_number(required(map, key), key); }
long Reader::integer(const YAML::Node& map, std::string_view key) const { return as_integer(required(map, key), key); }

bool Reader::boolean(const YAML::Node& map, std::string_view key) const {
  const YAML::Node n = required(map, key);
  if (n.IsScalar() && n.Scalar() == "true") return true;
  if (n.IsScalar() && n.Scalar() == "false") return false;
  fail(n, key, fmt::format("expected true or false, found '{}'",
                           n.IsScalar() ? excerpt(n.Scalar()) : std::string("a list or map")));
}

Eigen::Vector3d Reader::vec3(const YAML::Node& map, std::string_view key) const {
  const YAML::Node n = required(map, key);
  if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected a list of 3 numbers, e.g. [1.0, 2.0, 0.5]");
  return {as_number(n[0], key), as_number(n[1], key), as_number(n[2], key)};
}

std::vector<std::string> Reader::strings(const YAML::Node& map, std::string_view key) const {
  const YAML::Node n = required(map, key);
  if (!n.IsSequence() || n.size() == 0) fail(n, key, "expected a non-empty list of names");
  std::vector<std::string> out;
  for (const auto& e : n) out.push_back(as_string(e, key));
  return out;
}

}  // namespace cbostm::yaml
