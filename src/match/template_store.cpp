#include <cbostm/match/template_store.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/visibility.hpp>
#include <cbostm/match/site.hpp>

#include "util/atomic_file.hpp"
#include "match/yaml_util.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <fstream>
#include <unistd.h>

namespace cbostm {
namespace {

// Version 3 added `sight`, version 2 `checksum`; files of versions 1 (no checksum) and 2 (no
// sight) still load (docs/templates.md).
constexpr std::string_view kFormat = "cbostm-template/3";
constexpr std::string_view kFormatV2 = "cbostm-template/2";
constexpr std::string_view kFormatV1 = "cbostm-template/1";

// FNV-1a (64 bit) over what decides a match: object, label, robot, grid, fingerprint, the number
// of occupied cells and every bit of `bits` and `shifted`. Informational keys (source,
// recorded_at, points, reference) are left out. It finds damage (a flipped bit, a truncated or
// hand-edited file), not an attacker who can write the store, who could recompute it.
char sight_digit(Sight s);

std::string template_checksum(const Template& t) {
  std::uint64_t h = 14695981039346656037ULL;
  const auto feed = [&h](std::string_view text) {
    for (const char c : text) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
  };
  feed(fmt::format("{}\n{}\n{}\n{}x{}x{}\n{}\n{}\n", t.object_id, t.label, t.robot, t.grid.nx, t.grid.ny, t.grid.nz,
                   t.fingerprint, t.bits.count()));
  const auto feed_bits = [&](const Signature& bits) {
    std::string digits(bits.size(), '0');
    for (std::size_t i = 0; i < bits.size(); ++i)
      if (bits.test(i)) digits[i] = '1';
    feed(digits);
    feed("\n");
  };
  feed_bits(t.bits);
  for (const Signature& s : t.shifted) feed_bits(s);
  if (t.sight) {  // version 3: a version 2 file, which has none, keeps its checksum
    std::string digits(t.sight->size(), '0');
    for (std::size_t i = 0; i < digits.size(); ++i) digits[i] = sight_digit(t.sight->at(i));
    feed("sight\n");
    feed(digits);
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

// One line per z layer, rows y = 0.. separated by spaces, x from left to right; `digit(i)` gives
// cell i's character.
template <typename Digit>
std::string format_layers(const GridShape& g, Digit digit, std::string_view indent) {
  std::string out;
  for (int z = 0; z < g.nz; ++z) {
    out += indent;
    out += "- \"";
    for (int y = 0; y < g.ny; ++y) {
      if (y > 0) out += ' ';
      for (int x = 0; x < g.nx; ++x) out += digit(g.index(x, y, z));
    }
    out += "\"\n";
  }
  return out;
}

std::string format_bits(const Signature& bits, const GridShape& g, std::string_view indent = "  ") {
  return format_layers(g, [&](std::size_t i) { return bits.test(i) ? '1' : '0'; }, indent);
}

char sight_digit(Sight s) { return static_cast<char>('0' + static_cast<int>(s)); }

std::string format_sight(const CellSight& sight, const GridShape& g) {
  return format_layers(g, [&](std::size_t i) { return sight_digit(sight.at(i)); }, "  ");
}

// The digits of format_layers, each checked to lie in '0'..`highest`; calls `cell(i, digit)`.
template <typename Cell>
void parse_layers(const yaml::Reader& r, const YAML::Node& node, const GridShape& g, const char* key, char highest,
                  Cell cell) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(g.nz))
    r.fail(node, key, fmt::format("expected {} layers (one per z), found {}", g.nz, node.IsSequence() ? node.size() : 0));
  for (int z = 0; z < g.nz; ++z) {
    const YAML::Node layer = node[static_cast<std::size_t>(z)];
    const std::string text = r.as_string(layer, key);
    const std::size_t expected = static_cast<std::size_t>(g.ny) * (g.nx + 1) - 1;
    if (text.size() != expected)
      r.fail(layer, key, fmt::format("layer z={} must be {} rows of {} digits separated by spaces", z, g.ny, g.nx));
    for (int y = 0; y < g.ny; ++y) {
      for (int x = 0; x < g.nx; ++x) {
        const char c = text[static_cast<std::size_t>(y) * (g.nx + 1) + x];
        if (c < '0' || c > highest)
          r.fail(layer, key, fmt::format("layer z={}: '{}' is not a digit 0..{}", z, c, highest));
        cell(g.index(x, y, z), c);
      }
      if (y + 1 < g.ny && text[static_cast<std::size_t>(y) * (g.nx + 1) + g.nx] != ' ')
        r.fail(layer, key, fmt::format("layer z={}: rows must be separated by one space", z));
    }
  }
}

Signature parse_bits(const yaml::Reader& r, const YAML::Node& node, const GridShape& g) {
  Signature s(g.cells());
  parse_layers(r, node, g, "bits", '1', [&](std::size_t i, char c) { s.set(i, c == '1'); });
  return s;
}

CellSight parse_sight(const yaml::Reader& r, const YAML::Node& node, const GridShape& g) {
  CellSight s{Signature(g.cells()), Signature(g.cells()), Signature(g.cells()), Signature(g.cells())};
  parse_layers(r, node, g, "sight", '3', [&](std::size_t i, char c) { s.set(i, static_cast<Sight>(c - '0')); });
  return s;
}

std::int64_t mtime_of(const std::filesystem::directory_entry& e) {
  std::error_code ec;
  const auto t = e.last_write_time(ec);
  return ec ? 0 : static_cast<std::int64_t>(t.time_since_epoch().count());
}

bool is_template_file(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  return p.extension() == ".yaml" && !name.empty() && name[0] != '.' && name.find(".tmp.") == std::string::npos;
}

}  // namespace

Template read_template_file(const std::filesystem::path& path) {
  const YAML::Node root = yaml::load_file(path);
  const yaml::Reader r(path);
  if (!root.IsDefined() || root.IsNull()) throw Error(fmt::format("{}: the template file is empty", path.string()));
  r.expect_map(root, "template", {"format", "object", "label", "robot", "grid", "fingerprint", "source", "recorded_at",
                                  "points", "occupied", "checksum", "bits", "shifted", "sight", "reference"});
  const std::string format = r.string(root, "format");
  if (format != kFormat && format != kFormatV2 && format != kFormatV1)
    r.fail(root["format"], "format",
           fmt::format("'{}' is not {}, {} or {} (re-record the template)", yaml::excerpt(format), kFormat, kFormatV2,
                       kFormatV1));
  Template t;
  t.file = path;
  t.object_id = r.string(root, "object");
  t.label = r.string(root, "label");
  if (root["robot"].IsDefined() && !root["robot"].IsNull()) t.robot = r.string(root, "robot");
  const YAML::Node grid = r.required(root, "grid");
  if (!grid.IsSequence() || grid.size() != 3) r.fail(grid, "grid", "expected [nx, ny, nz]");
  long n[3];
  for (std::size_t i = 0; i < 3; ++i) {
    n[i] = r.as_integer(grid[i], "grid");
    if (n[i] < 1 || n[i] > 1024) r.fail(grid[i], "grid", "each count must be in 1..1024");
  }
  if (n[0] * n[1] * n[2] > kMaxGridCells)
    r.fail(grid, "grid", fmt::format("{} cells; at most {} (kMaxGridCells)", n[0] * n[1] * n[2], kMaxGridCells));
  t.grid = {static_cast<int>(n[0]), static_cast<int>(n[1]), static_cast<int>(n[2])};
  t.fingerprint = r.string(root, "fingerprint");
  if (root["source"].IsDefined()) t.source = r.string(root, "source");
  if (root["recorded_at"].IsDefined()) t.recorded_at = r.string(root, "recorded_at");
  if (root["points"].IsDefined()) {
    const long p = r.integer(root, "points");
    if (p < 0) r.fail(root["points"], "points", "must be >= 0");
    t.points = static_cast<std::size_t>(p);
  }
  t.bits = parse_bits(r, r.required(root, "bits"), t.grid);
  if (const YAML::Node sh = root["shifted"]; sh.IsDefined()) {
    const auto& shifts = search_shifts();
    if (!sh.IsSequence() || sh.size() + 1 != shifts.size())
      r.fail(sh, "shifted", fmt::format("expected the {} shifts of the shift search", shifts.size() - 1));
    for (std::size_t i = 0; i < sh.size(); ++i) {
      r.expect_map(sh[i], "shifted", {"shift", "bits"});
      const YAML::Node at = r.required(sh[i], "shift");
      const Eigen::Vector3i& want = shifts[i + 1];
      if (!at.IsSequence() || at.size() != 2 || r.as_integer(at[0], "shifted.shift") != want.x() ||
          r.as_integer(at[1], "shifted.shift") != want.y())
        r.fail(at, "shifted.shift", fmt::format("entry {} must be [{}, {}]", i + 1, want.x(), want.y()));
      t.shifted.push_back(parse_bits(r, r.required(sh[i], "bits"), t.grid));
    }
  }
  if (const YAML::Node sight = root["sight"]; sight.IsDefined()) {
    if (format != kFormat)
      r.fail(sight, "sight", fmt::format("{} files have none; the format line was edited", yaml::excerpt(format)));
    t.sight = parse_sight(r, sight, t.grid);
  }
  if (root["reference"].IsDefined()) {
    const std::filesystem::path ref = r.string(root, "reference");
    t.reference = ref.is_absolute() ? ref : path.parent_path() / ref;
  }
  // Every recorder ever wrote `occupied`; a file without it was edited.
  if (static_cast<std::size_t>(r.integer(root, "occupied")) != t.bits.count())
    r.fail(root["occupied"], "occupied", fmt::format("says {} but bits hold {} occupied cells (file damaged?)",
                                                     r.integer(root, "occupied"), t.bits.count()));
  if (format != kFormatV1) {
    const std::string written = r.string(root, "checksum");
    if (const std::string actual = template_checksum(t); written != actual)
      r.fail(root["checksum"], "checksum",
             fmt::format("'{}' but the contents give '{}': the file was damaged or edited; re-record it",
                         yaml::excerpt(written), actual));
  } else if (root["checksum"].IsDefined()) {
    r.fail(root["checksum"], "checksum", fmt::format("{} files have none; the format line was edited", kFormatV1));
  }
  return t;
}

void write_template_file(const std::filesystem::path& path, const Template& t) {
  if (t.bits.size() != t.grid.cells())
    throw Error(fmt::format("{}: template has {} bits for a {}x{}x{} grid", path.string(), t.bits.size(), t.grid.nx,
                            t.grid.ny, t.grid.nz));
  std::string text;
  text += "# cbostm template: the occupancy signature of one recorded frame (docs/templates.md)\n";
  text += fmt::format("format: {}\n", kFormat);
  text += fmt::format("object: \"{}\"\nlabel: \"{}\"\n", t.object_id, t.label);
  if (!t.robot.empty()) text += fmt::format("robot: \"{}\"\n", t.robot);
  text += fmt::format("grid: [{}, {}, {}]\n", t.grid.nx, t.grid.ny, t.grid.nz);
  text += fmt::format("fingerprint: \"{}\"\n", t.fingerprint);
  std::string source = t.source;
  std::replace(source.begin(), source.end(), '"', '\'');
  text += fmt::format("source: \"{}\"\nrecorded_at: \"{}\"\n", source, t.recorded_at);
  text += fmt::format("points: {}\noccupied: {}\n", t.points, t.bits.count());
  text += fmt::format("checksum: \"{}\"\n", template_checksum(t));
  if (!t.reference.empty()) {
    const auto rel = t.reference.parent_path() == path.parent_path() ? t.reference.filename() : t.reference;
    text += fmt::format("reference: \"{}\"\n", rel.string());
  }
  text += "# one line per z layer, bottom first; in each, rows y = 0.. separated by spaces, x from left to right\n";
  text += "bits:\n" + format_bits(t.bits, t.grid);
  if (!t.shifted.empty()) {
    const auto& shifts = search_shifts();
    if (t.shifted.size() + 1 != shifts.size())
      throw Error(fmt::format("{}: template has {} shifted signatures, not {}", path.string(), t.shifted.size(),
                              shifts.size() - 1));
    text += "# the same area moved by [x, y] half cells, as the shift search reads it\nshifted:\n";
    for (std::size_t i = 0; i < t.shifted.size(); ++i) {
      if (t.shifted[i].size() != t.grid.cells())
        throw Error(fmt::format("{}: shifted signature {} has {} bits", path.string(), i + 1, t.shifted[i].size()));
      text += fmt::format("  - shift: [{}, {}]\n    bits:\n", shifts[i + 1].x(), shifts[i + 1].y());
      text += format_bits(t.shifted[i], t.grid, "      ");
    }
  }
  if (t.sight) {
    if (t.sight->size() != t.grid.cells())
      throw Error(fmt::format("{}: template has {} cells of sight for a {}x{}x{} grid", path.string(), t.sight->size(),
                              t.grid.nx, t.grid.ny, t.grid.nz));
    text += "# how each cell was seen: 3 visible (the rays reached it), 2 no return, 1 occluded, 0 out of view\n";
    text += "sight:\n" + format_sight(*t.sight, t.grid);
  }
  write_file_atomically(path, text);
}

void check_template_against(const Template& t, const ObjectSpec& o, const std::filesystem::path& site_path) {
  const std::string where = t.file.empty() ? std::string("template") : t.file.string();
  if (t.object_id != o.id)
    throw Error(fmt::format("{}: object: recorded for '{}', not '{}'", where, t.object_id, o.id));
  if (!o.has_label(t.label))
    throw Error(fmt::format("{}: label: '{}' is not a label of {} in {}", where, t.label, o.id, site_path.string()));
  if (t.grid != o.grid)
    throw Error(fmt::format("{}: grid: recorded on a {}x{}x{} grid, but {} in {} has {}x{}x{}; re-record it", where,
                            t.grid.nx, t.grid.ny, t.grid.nz, o.id, site_path.string(), o.grid.nx, o.grid.ny, o.grid.nz));
  if (t.fingerprint != area_fingerprint(o))
    throw Error(fmt::format("{}: fingerprint: the area or min_points of {} changed in {} since it was recorded; "
                            "re-record it",
                            where, o.id, site_path.string()));
}

TemplateStore::TemplateStore(std::filesystem::path dir, OnBadFile on_bad) : dir_(std::move(dir)), on_bad_(on_bad) {}

bool TemplateStore::refresh(const Site& site) {
  std::map<std::filesystem::path, std::pair<std::uintmax_t, std::int64_t>> now;
  std::error_code ec;
  if (std::filesystem::is_directory(dir_, ec)) {
    for (auto it = std::filesystem::recursive_directory_iterator(dir_, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_directory(ec) && it->path().filename().string().starts_with(".")) {
        it.disable_recursion_pending();  // a batch being staged (TemplateBatch), or not ours
        continue;
      }
      if (!it->is_regular_file(ec) || !is_template_file(it->path())) continue;
      now[it->path()] = {it->file_size(ec), mtime_of(*it)};
    }
  } else if (std::filesystem::exists(dir_, ec)) {
    throw Error(fmt::format("{}: the template store must be a directory", dir_.string()));
  }
  if (loaded_ && now == seen_) return false;

  std::vector<Template> loaded;
  std::vector<std::string> problems;
  for (const auto& entry : now) {
    const std::filesystem::path& file = entry.first;
    try {
      Template t = read_template_file(file);
      const ObjectSpec* o = site.find_object(t.object_id);
      if (!o)
        throw Error(fmt::format("{}: object: '{}' is not in {}", file.string(), t.object_id, site.path.string()));
      check_template_against(t, *o, site.path);
      loaded.push_back(std::move(t));
    } catch (const Error& e) {
      if (on_bad_ == OnBadFile::fail) throw;
      problems.emplace_back(e.what());
    }
  }
  templates_ = std::move(loaded);
  problems_ = std::move(problems);
  seen_ = std::move(now);
  loaded_ = true;
  return true;
}

std::vector<const Template*> TemplateStore::for_all() const {
  std::vector<const Template*> out;
  out.reserve(templates_.size());
  for (const auto& t : templates_) out.push_back(&t);
  return out;
}

std::vector<const Template*> TemplateStore::for_object(const std::string& object_id) const {
  std::vector<const Template*> out;
  for (const auto& t : templates_)
    if (t.object_id == object_id) out.push_back(&t);
  return out;
}

std::filesystem::path TemplateStore::add(const Template& t) const {
  const std::filesystem::path path = path_for(t);
  write_template_file(path, t);
  return path;
}

std::filesystem::path TemplateStore::path_for(const Template& t) const {
  // A name that sorts by time and cannot collide with another recording of the same second.
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now).count();
  std::string stem = std::filesystem::path(t.source).stem().string();
  std::replace_if(stem.begin(), stem.end(), [](char c) { return !(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'); }, '_');
  if (stem.size() > 40) stem.resize(40);
  return dir_ / t.object_id / fmt::format("{}__{}__{:x}.yaml", t.label, stem.empty() ? "frame" : stem, ns);
}

namespace {

constexpr std::string_view kBatchPrefix = ".batch-";
constexpr const char* kManifest = "MANIFEST";

// On this host; EPERM means it runs under another user.
bool process_alive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

// The number after `prefix` up to the end or a '-', or 0 when there is none.
long pid_after(const std::string& name, std::string_view prefix) {
  const auto at = name.rfind(prefix);
  if (at == std::string::npos) return 0;
  long pid = 0;
  std::size_t i = at + prefix.size(), digits = 0;
  for (; i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])) && digits < 9; ++i, ++digits)
    pid = pid * 10 + (name[i] - '0');
  const bool ends = i == name.size() || name[i] == '-';
  return digits > 0 && ends ? pid : 0;
}

// Moves the listed files (relative paths) from `staging` into `dir` (those already moved are
// skipped, so that a commit cut short can be finished), then removes `staging`.
void move_into_place(const std::filesystem::path& staging, const std::filesystem::path& dir,
                     const std::vector<std::filesystem::path>& files) {
  std::error_code ec;
  for (const auto& rel : files) {
    const auto from = staging / rel, to = dir / rel;
    if (!std::filesystem::exists(from, ec)) continue;
    std::filesystem::create_directories(to.parent_path(), ec);
    std::filesystem::rename(from, to, ec);
    if (ec) throw Error(fmt::format("{}: cannot move it into place from {}: {}", to.string(), staging.string(), ec.message()));
  }
  std::filesystem::remove_all(staging, ec);
}

std::vector<std::filesystem::path> manifest_of(const std::filesystem::path& staging) {
  std::vector<std::filesystem::path> out;
  std::ifstream in(staging / kManifest);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.emplace_back(line);
  return out;
}

}  // namespace

TemplateBatch::TemplateBatch(const std::filesystem::path& store_dir) : dir_(store_dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error(fmt::format("{}: cannot create the template store: {}", dir_.string(), ec.message()));
  // What dead recorders left: their batches, finished or rolled back... (listed first: the
  // directory changes as they are repaired)
  std::vector<std::pair<std::filesystem::path, long>> dead_batches;
  for (const auto& e : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    const long pid = name.starts_with(kBatchPrefix) ? pid_after(name, kBatchPrefix) : 0;
    if (pid != 0 && e.is_directory(ec) && !process_alive(pid)) dead_batches.emplace_back(e.path(), pid);
  }
  for (const auto& [batch, pid] : dead_batches) {
    if (std::filesystem::exists(batch / kManifest, ec)) {
      const auto files = manifest_of(batch);
      move_into_place(batch, dir_, files);
      recovered_.push_back(fmt::format("{}: finished a batch of {} files that process {} was committing when it died",
                                       dir_.string(), files.size(), pid));
    } else {
      std::size_t n = 0;
      for (auto it = std::filesystem::recursive_directory_iterator(batch, ec);
           !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
        n += it->is_regular_file(ec) ? 1 : 0;
      std::filesystem::remove_all(batch, ec);
      recovered_.push_back(fmt::format("{}: removed an unfinished batch of {} files left by process {} (it died "
                                       "before committing: none of that run's templates were stored)",
                                       dir_.string(), n, pid));
    }
  }
  // ...and the temporary files of dead writers.
  std::vector<std::filesystem::path> stale_files;
  for (auto it = std::filesystem::recursive_directory_iterator(dir_, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_directory(ec) && it->path().filename().string().starts_with(".")) {
      it.disable_recursion_pending();
      continue;
    }
    const long pid = pid_after(it->path().filename().string(), ".tmp.");
    if (pid > 0 && it->is_regular_file(ec) && !process_alive(pid)) stale_files.push_back(it->path());
  }
  std::size_t stale = 0;
  for (const auto& f : stale_files) stale += std::filesystem::remove(f, ec) ? 1 : 0;
  if (stale > 0)
    recovered_.push_back(fmt::format("{}: removed {} temporary files of processes no longer running", dir_.string(), stale));

  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch()).count();
  staging_ = dir_ / fmt::format("{}{}-{:x}", kBatchPrefix, ::getpid(), ns);
  std::filesystem::create_directories(staging_, ec);
  if (ec) throw Error(fmt::format("{}: cannot create a staging directory: {}", staging_.string(), ec.message()));
}

TemplateBatch::~TemplateBatch() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
}

std::filesystem::path TemplateBatch::stage(const std::filesystem::path& final_path) {
  const std::filesystem::path rel = final_path.lexically_relative(dir_);
  if (rel.empty() || rel.is_absolute() || *rel.begin() == "..")
    throw Error(fmt::format("{}: not inside the template store {}", final_path.string(), dir_.string()));
  staged_.push_back(rel);
  const auto staged = staging_ / rel;
  std::error_code ec;
  std::filesystem::create_directories(staged.parent_path(), ec);
  return staged;
}

void TemplateBatch::commit() {
  // Reference clouds before the templates that name them, for a reader looking meanwhile.
  std::stable_partition(staged_.begin(), staged_.end(), [](const auto& p) { return p.extension() != ".yaml"; });
  std::string manifest;
  for (const auto& rel : staged_) manifest += rel.string() + "\n";
  write_file_atomically(staging_ / kManifest, manifest);  // from here on the batch is stored
  committed_ = true;
  move_into_place(staging_, dir_, staged_);
}

}  // namespace cbostm
