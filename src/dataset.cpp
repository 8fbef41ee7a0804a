#include <cbostm/dataset.hpp>

#include <cbostm/error.hpp>
#include <cbostm/site.hpp>

#include <fmt/core.h>

#include <algorithm>

namespace cbostm {

std::vector<LabelledFrame> list_split(const std::filesystem::path& dataset, const std::string& split, const Site& site) {
  namespace fs = std::filesystem;
  std::vector<LabelledFrame> out;
  const fs::path root = dataset / split;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& object_dir : fs::directory_iterator(root)) {
    if (!object_dir.is_directory()) continue;
    const std::string object_id = object_dir.path().filename().string();
    const ObjectSpec* object = site.find_object(object_id);
    if (!object)
      throw Error(fmt::format("{}: '{}' is not an object of {}", object_dir.path().string(), object_id, site.path.string()));
    for (const auto& label_dir : fs::directory_iterator(object_dir.path())) {
      if (!label_dir.is_directory()) continue;
      const std::string label = label_dir.path().filename().string();
      if (!object->has_label(label))
        throw Error(fmt::format("{}: '{}' is not a label of {} in {}", label_dir.path().string(), label, object_id,
                                site.path.string()));
      for (const auto& f : fs::directory_iterator(label_dir.path())) {
        const auto ext = f.path().extension();
        if (f.is_regular_file() && (ext == ".pcd" || ext == ".ply")) out.push_back({f.path(), object_id, label});
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
  return out;
}

}  // namespace cbostm
