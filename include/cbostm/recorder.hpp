#pragma once
// Template recording: the same preprocessing as classification, with the label given by a person.
#include <cbostm/frame.hpp>
#include <cbostm/site.hpp>
#include <cbostm/template_store.hpp>

#include <string>

namespace cbostm {

// The template of `object` as `frame` shows it. Throws cbostm::Error if `label` is not one of the
// object's labels. `recorded_at` is ISO 8601 UTC; `robot` may be empty.
[[nodiscard]] Template record_template(const Frame& frame, const Eigen::Isometry3d& W_T_S, const ObjectSpec& object,
                                       const std::string& label, const std::string& robot,
                                       const std::string& recorded_at);

}  // namespace cbostm
