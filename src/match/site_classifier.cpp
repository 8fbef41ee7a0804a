// Every object of a site that a frame shows, each by its ObjectMatcher.
#include <cbostm/match/site_classifier.hpp>

#include "match/view_cone.hpp"

#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/frame_camera.hpp>
#include <cbostm/core/visibility.hpp>

#include <algorithm>

namespace cbostm {

SiteClassifier::SiteClassifier(const Site& site, TemplateStore& store) : site_(site), store_(&store) {
  store_->refresh(site_);
  build(store_->for_all());
}

SiteClassifier::SiteClassifier(const Site& site, const std::vector<const Template*>& templates) : site_(site) {
  build(templates);
}

void SiteClassifier::build(const std::vector<const Template*>& templates) {
  std::map<std::string, std::vector<const Template*>> by_object;
  for (const Template* t : templates) by_object[t->object_id].push_back(t);
  matchers_.clear();
  for (const auto& o : site_.objects) matchers_.emplace(o.id, ObjectMatcher(o, by_object[o.id]));
}

bool SiteClassifier::refresh() {
  if (!store_ || !store_->refresh(site_)) return false;
  build(store_->for_all());
  return true;
}

std::size_t SiteClassifier::template_count() const {
  std::size_t n = 0;
  for (const auto& [id, m] : matchers_) n += m.templates().size();
  return n;
}

LabelThresholds SiteClassifier::thresholds(const std::string& object_id) const {
  const auto it = matchers_.find(object_id);
  return it == matchers_.end() ? LabelThresholds{} : it->second.thresholds();
}

const ObjectMatcher* SiteClassifier::matcher(const std::string& object_id) const {
  const auto it = matchers_.find(object_id);
  return it == matchers_.end() || it->second.templates().empty() ? nullptr : &it->second;
}

Classification SiteClassifier::classify_object(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                               const ObjectSpec& object) const {
  const std::optional<PinholeIntrinsics> K = frame_camera(frame);
  return matchers_.at(object.id).classify(frame, W_T_S, K ? &*K : nullptr);
}

std::vector<Classification> SiteClassifier::classify(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                                     const std::optional<std::string>& only) const {
  std::vector<Classification> out;
  if (only) {
    out.push_back(classify_object(frame, W_T_S, site_.object(*only)));
    return out;
  }
  std::optional<detail::ViewCone> cone;  // read off the frame only when an area comes up short of points
  const Eigen::Isometry3d S_T_W = W_T_S.inverse();
  // The frame's camera, once: each area then reads only the pixels it projects to.
  const std::optional<PinholeIntrinsics> camera = frame_camera(frame);
  const PinholeIntrinsics* K = camera ? &*camera : nullptr;
  for (const auto& o : site_.objects) {
    const ObjectMatcher& m = matchers_.at(o.id);
    if (m.templates().empty()) continue;  // nothing recorded for it yet: nothing to say
    const AreaReading reading = m.read(frame, W_T_S, K);
    // In view: enough points in the area, or the area's centre inside the frame's view cone (an
    // obstruction close to the camera leaves the area empty, and that is worth reporting).
    const bool enough_points = reading.occupancy.points_in_area >= std::max<std::size_t>(o.min_area_points, 1);
    if (!enough_points) {
      if (!cone) cone.emplace(frame);
      if (!cone->sees(S_T_W * o.area.center)) continue;
    }
    out.push_back(m.classify(reading));
  }
  return out;
}

}  // namespace cbostm
