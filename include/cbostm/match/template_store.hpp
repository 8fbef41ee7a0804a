#pragma once
// Recorded templates: one human-readable YAML file each, in a directory. Format in docs/templates.md.
#include <cbostm/core/area.hpp>
#include <cbostm/core/signature.hpp>
#include <cbostm/core/visibility.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

struct Site;
struct ObjectSpec;

struct Template {
  std::string object_id;
  std::string label;
  std::string robot;  // empty when not recorded by a named robot
  GridShape grid;
  std::string fingerprint;  // area_fingerprint() of the object when recorded
  std::string source;       // frame it was recorded from
  std::string recorded_at;  // ISO 8601, UTC
  std::size_t points = 0;   // points in the area when recorded
  Signature bits;
  // The area as the frame showed it moved by search_shifts()[1..] half cells, in that order (see
  // occupancy.hpp): what the shift search would have read, so that the `auto` threshold can be
  // worked out from shifted matches as frames are scored. Empty in templates recorded without it.
  std::vector<Signature> shifted;
  // How the recorded frame saw each cell, at zero shift (visibility.hpp): what the frame could tell
  // about it. None in templates recorded from an unorganised frame or before format 3.
  std::optional<CellSight> sight;
  // Optional reference cloud of the object for pose estimation: a PCD of the cropped points in the
  // world frame, stored beside the template file (relative path in the file, absolute here).
  std::filesystem::path reference;
  std::filesystem::path file;  // where it is stored (empty until stored)
};

[[nodiscard]] Template read_template_file(const std::filesystem::path& path);
// Atomic: written beside the target, then renamed over it.
void write_template_file(const std::filesystem::path& path, const Template& t);
// Throws cbostm::Error when `t` does not belong to `object` as the site file describes it now.
void check_template_against(const Template& t, const ObjectSpec& object, const std::filesystem::path& site_path);

class TemplateStore {
 public:
  enum class OnBadFile { fail, skip };  // skip: refused files are listed in problems()

  explicit TemplateStore(std::filesystem::path dir, OnBadFile on_bad = OnBadFile::fail);

  // Re-reads the directory when a file was added, removed or changed since the last call
  // (so templates can be recorded while a long run goes on). Returns true if it reloaded.
  bool refresh(const Site& site);

  [[nodiscard]] std::vector<const Template*> for_object(const std::string& object_id) const;
  [[nodiscard]] std::vector<const Template*> for_all() const;
  [[nodiscard]] const std::vector<Template>& all() const { return templates_; }
  [[nodiscard]] const std::vector<std::string>& problems() const { return problems_; }
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }

  // Stores a new template under dir/<object>/ and returns its file; the store sees it on the next refresh().
  std::filesystem::path add(const Template& t) const;
  // The file add() would store `t` in (a name that sorts by time and does not collide).
  [[nodiscard]] std::filesystem::path path_for(const Template& t) const;

 private:
  std::filesystem::path dir_;
  OnBadFile on_bad_;
  std::map<std::filesystem::path, std::pair<std::uintmax_t, std::int64_t>> seen_;  // size, mtime
  std::vector<Template> templates_;
  std::vector<std::string> problems_;
  bool loaded_ = false;
};

// One recording run's files, all stored or none (docs/templates.md#batches). Files are written
// under a hidden staging directory DIR/.batch-<pid>-<n>/ mirroring their final paths; commit()
// writes a MANIFEST there last, then moves each file into place and removes the directory. A
// batch destroyed without commit() is removed. Readers of the store never look into hidden
// directories.
//
// Opening a batch also repairs what dead processes left in the store (same host): a batch
// without MANIFEST is removed (it never finished staging), one with MANIFEST is moved into place
// (it died while committing), and temporary files `*.tmp.<pid>` of processes no longer running
// are deleted. recovered() says what was done, one line each, for the caller to print.
class TemplateBatch {
 public:
  explicit TemplateBatch(const std::filesystem::path& store_dir);
  ~TemplateBatch();
  TemplateBatch(const TemplateBatch&) = delete;
  TemplateBatch& operator=(const TemplateBatch&) = delete;

  // Where to write the file that is to end up at `final_path` (inside the store directory).
  [[nodiscard]] std::filesystem::path stage(const std::filesystem::path& final_path);
  // Moves every staged file into place. Throws cbostm::Error (the batch is then finished by the
  // next TemplateBatch on the store).
  void commit();
  [[nodiscard]] const std::vector<std::string>& recovered() const { return recovered_; }

 private:
  std::filesystem::path dir_, staging_;
  std::vector<std::filesystem::path> staged_;  // relative to dir_
  std::vector<std::string> recovered_;
  bool committed_ = false;
};

}  // namespace cbostm
