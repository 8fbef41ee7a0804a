#pragma once
// Puts a pose beside a classification: for objects with a reference cloud kept with one of their
// templates (cboscan record --reference), the pose of the object and, for hinged objects, the
// opening angle. Estimators are built once per reference file and reused.
#include <cbostm/classifier.hpp>
#include <cbostm/frame.hpp>
#include <cbostm/site.hpp>
#include <cbostm/template_store.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cbostm {

class PoseEstimator;

// A reference cloud as stored beside a template: points in the object frame O, VIEWPOINT = W_T_O.
void write_reference_cloud(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& world_points,
                           const Eigen::Isometry3d& W_T_O);

// A model of the object (points in O, e.g. sampled from CAD; cboscan record --reference-model) stored
// as a reference: its normals kept (taken to point out of the solid), points with a non-finite
// coordinate or normal dropped, VIEWPOINT = W_T_O. Throws cbostm::Error naming the
// model's source when fewer than 10 points are left.
void write_reference_model(const std::filesystem::path& path, const Frame& model_in_O, const Eigen::Isometry3d& W_T_O);

// Which template's reference a pose is fitted to when the winning label's template has none.
enum class ReferenceFallback {
  any_label,   // any template of the object with a reference (the same object in another pose)
  same_state,  // only one of a label with the winner's state (a missing object's wall gives no pose)
};

class ObjectPoser {
 public:
  // The template whose reference a classification is fitted to: for hinged objects one of the first
  // label (the closed leaf), else one of the winning label, else per `fallback`; nullptr if none.
  [[nodiscard]] static const Template* choose_reference(const ObjectSpec& object, const std::string& best_match,
                                                        const std::vector<const Template*>& templates,
                                                        ReferenceFallback fallback);

  ObjectPoser();
  ~ObjectPoser();
  ObjectPoser(const ObjectPoser&) = delete;
  ObjectPoser& operator=(const ObjectPoser&) = delete;

  // Sets c.pose when a template of the object has a reference, and returns an empty string;
  // otherwise returns why there is no pose ("no reference" when none was recorded).
  // Hinged objects use the reference of their first label (the closed leaf) and report the angle.
  std::string attach(Classification& c, const ObjectSpec& object, const std::vector<const Template*>& templates,
                     const Frame& frame, const Eigen::Isometry3d& W_T_S);

  // Where O stood in `t`'s reference (its W_T_O), read once with the reference.
  [[nodiscard]] Eigen::Isometry3d reference_pose(const ObjectSpec& object, const Template& t);

 private:
  const PoseEstimator& estimator_for(const ObjectSpec& object, const Template& t);
  std::map<std::string, std::unique_ptr<PoseEstimator>> estimators_;  // by object id + reference file
};

}  // namespace cbostm
