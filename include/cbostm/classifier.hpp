#pragma once
// Spatial template matching: the signature of an area against the templates of its object.
#include <cbostm/frame.hpp>
#include <cbostm/site.hpp>
#include <cbostm/template_store.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cbostm {

// Where the object is and how it is turned, when a pose estimator ran (see pose issue).
struct PoseEstimate {
  Eigen::Isometry3d W_T_O = Eigen::Isometry3d::Identity();
  double fitness = 0.0;                // share of points explained by the reference, in [0, 1]
  double rmse = 0.0;                   // [m] of the inliers
  std::optional<double> angle_deg;     // opening angle about the hinge, for hinged objects
};

struct Classification {
  std::string object_id;
  std::string model;
  std::string label;           // the winner, or the object's on_reject label
  double score = 0.0;          // of the best template, in [0, 1]
  std::string runner_up;       // best label other than the winner's template label; empty if none
  double runner_up_score = 0.0;
  std::string best_match;      // label of the best template (differs from `label` when rejected)
  bool rejected = false;       // best score below the threshold
  double threshold = 0.0;      // the reject threshold in force
  std::size_t points = 0;      // points in the area
  Signature signature;
  std::optional<PoseEstimate> pose;
};

// Score of signature `s` against template bits `t` (same size) under `scoring`, in [0, 1].
[[nodiscard]] double match_score(const Signature& s, const Signature& t, Scoring scoring);

// The `auto` reject threshold from the templates themselves: for each template, its best score
// against the other templates of the same label (leave-one-out); the threshold sits below that
// distribution by a robust margin (docs/method.md). nullopt when no label has two templates.
[[nodiscard]] std::optional<double> auto_reject_threshold(const ObjectSpec& object,
                                                          const std::vector<const Template*>& templates);

// Classifies one object from its signature. `templates` must all belong to `object`.
[[nodiscard]] Classification classify_signature(const Signature& signature, std::size_t points,
                                                const ObjectSpec& object,
                                                const std::vector<const Template*>& templates,
                                                double reject_threshold);

// The whole per-frame job for a site: each object whose area the frame covers (or just `only`).
class SiteClassifier {
 public:
  SiteClassifier(const Site& site, TemplateStore& store);

  // Re-reads the store if it changed and recomputes the `auto` thresholds.
  void refresh();

  [[nodiscard]] std::vector<Classification> classify(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                                     const std::optional<std::string>& only = std::nullopt);
  [[nodiscard]] Classification classify_object(const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                               const ObjectSpec& object);
  [[nodiscard]] double threshold(const std::string& object_id) const;

 private:
  const Site& site_;
  TemplateStore& store_;
  std::map<std::string, double> thresholds_;
};

}  // namespace cbostm
