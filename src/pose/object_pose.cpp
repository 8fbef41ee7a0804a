#include <cbostm/pose/object_pose.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/pose/pose_estimator.hpp>
#include <cbostm/pose/model_symmetries.hpp>
#include <cbostm/pose/pose_reference.hpp>

#include <fmt/core.h>

namespace cbostm {

void write_reference_model(const std::filesystem::path& path, const Frame& model_in_O, const Eigen::Isometry3d& W_T_O) {
  Frame f;
  const bool normals = !model_in_O.normals.empty();
  if (normals && model_in_O.normals.size() != model_in_O.points.size())
    throw Error(fmt::format("{}: {} normals for {} points", model_in_O.source, model_in_O.normals.size(),
                            model_in_O.points.size()));
  f.points.reserve(model_in_O.points.size());
  for (std::size_t i = 0; i < model_in_O.points.size(); ++i) {
    if (!model_in_O.points[i].allFinite() || (normals && !model_in_O.normals[i].allFinite())) continue;
    f.points.push_back(model_in_O.points[i]);
    if (normals) f.normals.push_back(model_in_O.normals[i]);
  }
  if (f.points.size() < 10)
    throw Error(fmt::format("{}: {} valid points; a reference model needs at least 10", model_in_O.source,
                            f.points.size()));
  f.width = static_cast<std::uint32_t>(f.points.size());
  f.height = 1;
  f.W_T_S = W_T_O;
  write_pcd(path, f, PcdEncoding::binary);
}

void write_reference_cloud(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& world_points,
                           const Eigen::Isometry3d& W_T_O) {
  Frame cloud;
  cloud.source = path.string();
  const Eigen::Isometry3f O_T_W = W_T_O.inverse().cast<float>();
  cloud.points.reserve(world_points.size());
  for (const auto& p : world_points) cloud.points.push_back(O_T_W * p);
  write_reference_model(path, cloud, W_T_O);
}

ObjectPoser::ObjectPoser() = default;
ObjectPoser::~ObjectPoser() = default;

const PoseEstimator& ObjectPoser::estimator_for(const ObjectSpec& object, const Template& t) const {
  const std::string key = object.id + "|" + t.reference.string();
  // Built under the lock: two threads asking for the same reference read it once.
  const std::lock_guard lock(mutex_);
  auto it = estimators_.find(key);
  if (it != estimators_.end()) return *it->second;
  const Frame cloud = read_frame(t.reference);  // points in O, VIEWPOINT = W_T_O
  PoseReference ref = reference_from_cloud(cloud, cloud.W_T_S);
  // A model of the whole object may be symmetric (a box); then the reported pose is the equivalent
  // nearest the reference's, and hypotheses that differ only by a symmetry are not searched twice.
  ref.symmetries = model_symmetries(ref.points);
  PoseOptions options;
  switch (object.pose.search) {
    case PoseSpec::Search::full: options.search = RotationSearch::full; break;
    case PoseSpec::Search::yaw: options.search = RotationSearch::yaw; break;
    case PoseSpec::Search::nearby: options.search = RotationSearch::nearby; break;
  }
  if (object.hinge) {
    options.hinge = HingeConstraint{*object.hinge};
    options.min_fitness = 0.25;  // the area also holds the frame, which the leaf does not explain
  }
  if (object.pose.min_fitness) options.min_fitness = *object.pose.min_fitness;
  auto est = std::make_unique<PoseEstimator>(std::move(ref), options);
  return *estimators_.emplace(key, std::move(est)).first->second;
}

const Template* ObjectPoser::choose_reference(const ObjectSpec& object, const std::string& best_match,
                                              const std::vector<const Template*>& templates) {
  const std::string& wanted = object.hinge ? object.labels.front() : best_match;
  for (const Template* t : templates)
    if (!t->reference.empty() && t->label == wanted) return t;
  if (object.hinge) return nullptr;
  for (const Template* t : templates)
    if (!t->reference.empty() && object.state_of(t->label) == object.state_of(wanted)) return t;
  return nullptr;
}

Eigen::Isometry3d ObjectPoser::reference_pose(const ObjectSpec& object, const Template& t) const {
  return estimator_for(object, t).reference().W_T_O;
}

PoseAttempt ObjectPoser::estimate(const ObjectSpec& object, const Template& reference, const FrameView& frame,
                                  const Eigen::Isometry3d& W_T_S) const {
  const std::optional<Eigen::Vector3d> viewpoint =
      object.pose.viewpoint ? std::optional<Eigen::Vector3d>(W_T_S.translation()) : std::nullopt;
  const AreaBox around = object.hinge ? with_wall_context(object.area) : object.area;
  PoseResult r =
      estimator_for(object, reference).estimate(crop_to_area(frame, W_T_S, around), viewpoint, object.area);
  return {std::move(r.pose), std::move(r.reason)};
}

}  // namespace cbostm
