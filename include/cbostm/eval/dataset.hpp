#pragma once
// The labelled dataset layout (docs/dataset.md):
//   DATASET/site.yaml
//   DATASET/train/<object-id>/<label>/*.pcd   templates are recorded from these
//   DATASET/test/<object-id>/<label>/*.pcd    these are classified and scored
//   DATASET/references/<object-id>.pcd        optional: a model of the object, for its pose
#include <cbostm/match/template_store.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cbostm {

struct Site;

struct LabelledFrame {
  std::filesystem::path file;
  std::string object_id;
  std::string label;
};

// Every frame (.pcd/.ply) of DATASET/<split>, sorted by path. Folders naming an object or label the
// site file does not know are errors that name the folder; a missing split folder gives an empty list.
[[nodiscard]] std::vector<LabelledFrame> list_split(const std::filesystem::path& dataset, const std::string& split,
                                                    const Site& site);

// Gives every template of an object that has DATASET/references/<object>.pcd that model as its
// reference (absolute path), as `cboscan record --reference-model` would.
void attach_dataset_references(const std::filesystem::path& dataset, std::vector<Template>& templates);

}  // namespace cbostm
