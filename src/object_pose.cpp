#include <cbostm/object_pose.hpp>

#include <cbostm/error.hpp>
#include <cbostm/io.hpp>
#include <cbostm/occupancy.hpp>
#include <cbostm/pose_estimator.hpp>
#include <cbostm/pose_reference.hpp>

#include <fmt/core.h>

namespace cbostm {

void write_reference_cloud(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& world_points,
                           const Eigen::Isometry3d& W_T_O) {
  Frame f;
  const Eigen::Isometry3f O_T_W = W_T_O.inverse().cast<float>();
  f.points.reserve(world_points.size());
  for (const auto& p : world_points) f.points.push_back(O_T_W * p);
  f.width = static_cast<std::uint32_t>(f.points.size());
  f.height = 1;
  f.W_T_S = W_T_O;
  write_pcd(path, f, PcdEncoding::binary);
}

ObjectPoser::ObjectPoser() = default;
ObjectPoser::~ObjectPoser() = default;

const PoseEstimator& ObjectPoser::estimator_for(const ObjectSpec& object, const Template& t) {
  const std::string key = object.id + "|" + t.reference.string();
  auto it = estimators_.find(key);
  if (it != estimators_.end()) return *it->second;
  const Frame ref = read_frame(t.reference);  // points in O, VIEWPOINT = W_T_O
  PoseOptions options;
  if (object.hinge) {
    options.hinge = HingeConstraint{*object.hinge};
    options.min_fitness = 0.25;  // the area also holds the frame, which the leaf does not explain
  }
  auto est = std::make_unique<PoseEstimator>(reference_from_cloud(ref, ref.W_T_S), options);
  return *estimators_.emplace(key, std::move(est)).first->second;
}

std::string ObjectPoser::attach(Classification& c, const ObjectSpec& object,
                                const std::vector<const Template*>& templates, const Frame& frame,
                                const Eigen::Isometry3d& W_T_S) {
  // Which reference: the closed leaf for hinged objects, else one of the winning label, else any.
  const Template* chosen = nullptr;
  const std::string& wanted = object.hinge ? object.labels.front() : c.best_match;
  for (const Template* t : templates)
    if (!t->reference.empty() && t->label == wanted) {
      chosen = t;
      break;
    }
  if (!chosen && !object.hinge)
    for (const Template* t : templates)
      if (!t->reference.empty()) {
        chosen = t;
        break;
      }
  if (!chosen)
    return object.hinge ? fmt::format("no reference of '{}' (the closed leaf) recorded", wanted) : "no reference recorded";
  const PoseResult r =
      estimator_for(object, *chosen).estimate(crop_to_area(frame.points, W_T_S, object.area), W_T_S.translation(),
                                              object.area);
  if (!r.ok()) return r.reason;
  c.pose = r.pose;
  return {};
}

}  // namespace cbostm
