#pragma once
// Template recording: the same preprocessing as classification, with the label given by a person.
#include <cbostm/core/frame.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <filesystem>
#include <string>

namespace cbostm {

// The template of `object` as `frame` shows it. Throws cbostm::Error if `label` is not one of the
// object's labels. `recorded_at` is ISO 8601 UTC; `robot` may be empty.
[[nodiscard]] Template record_template(const Frame& frame, const Eigen::Isometry3d& W_T_S, const ObjectSpec& object,
                                       const std::string& label, const std::string& robot,
                                       const std::string& recorded_at);

// Where the reference kept with a template goes, beside its file (TemplateStore::path_for): the
// recorded crop as NAME.reference.pcd, a model of the object, shared by a batch, as NAME.model.pcd.
[[nodiscard]] std::filesystem::path reference_cloud_file(const std::filesystem::path& template_file);
[[nodiscard]] std::filesystem::path reference_model_file(const std::filesystem::path& template_file);

}  // namespace cbostm
