#include <cbostm/eval/dataset.hpp>

#include <map>

#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/match/site.hpp>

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
        if (f.is_regular_file() && (ext == ".pcd" || ext == ".ply" || is_depth_image_path(f.path())))
          out.push_back({f.path(), object_id, label});
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
  return out;
}

void attach_dataset_references(const std::filesystem::path& dataset, std::vector<Template>& templates) {
  std::map<std::string, std::filesystem::path> found;  // by object; empty: it has none
  for (auto& t : templates) {
    auto it = found.find(t.object_id);
    if (it == found.end()) {
      const std::filesystem::path ref = dataset / "references" / (t.object_id + ".pcd");
      std::error_code ec;
      it = found.emplace(t.object_id, std::filesystem::is_regular_file(ref, ec) ? std::filesystem::absolute(ref)
                                                                                : std::filesystem::path())
               .first;
    }
    if (!it->second.empty()) t.reference = it->second;
  }
}

}  // namespace cbostm
