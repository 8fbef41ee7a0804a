#pragma once
// The pose of an object from the reference cloud kept with one of its templates, and for hinged
// objects the opening angle; and how such references are written.
#include <cbostm/core/frame.hpp>
#include <cbostm/core/frame_view.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>
#include <cbostm/pose/pose_estimate.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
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

// What fitting an object's reference to a frame gave: a pose, or why there is none.
struct PoseAttempt {
  std::optional<PoseEstimate> pose;
  std::string reason;  // empty with a pose
};

// Fits the references kept with templates (cboscan record --reference / --reference-model) to
// frames. Estimators are built once per reference file and reused; safe to use from several
// threads at once.
class ObjectPoser {
 public:
  // The template whose reference a match of `best_match` is fitted to (docs/pose.md, "Which
  // reference"): for hinged objects one of the first label (the closed leaf); else one of the
  // winning label, else one of a label with the same state (a missing extinguisher's wall fits the
  // present one's reference well enough to give a pose, so never across states); nullptr if none.
  [[nodiscard]] static const Template* choose_reference(const ObjectSpec& object, const std::string& best_match,
                                                        const std::vector<const Template*>& templates);

  ObjectPoser();
  ~ObjectPoser();
  ObjectPoser(const ObjectPoser&) = delete;
  ObjectPoser& operator=(const ObjectPoser&) = delete;

  // Fits `reference`'s cloud to the object's area in `frame` seen from W_T_S. Hinged objects report
  // their opening angle. Throws cbostm::Error when the reference file cannot be read.
  [[nodiscard]] PoseAttempt estimate(const ObjectSpec& object, const Template& reference, const FrameView& frame,
                                     const Eigen::Isometry3d& W_T_S) const;

  // Where O stood in `t`'s reference (its W_T_O): where the object belongs. Read once with the reference.
  [[nodiscard]] Eigen::Isometry3d reference_pose(const ObjectSpec& object, const Template& t) const;

 private:
  const PoseEstimator& estimator_for(const ObjectSpec& object, const Template& t) const;
  mutable std::mutex mutex_;  // guards estimators_; an estimator itself is immutable once built
  mutable std::map<std::string, std::unique_ptr<PoseEstimator>> estimators_;  // by object id + reference file
};

}  // namespace cbostm
