#pragma once
// Every object of a site that a frame shows, each by its ObjectMatcher.
#include <cbostm/match/object_matcher.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cbostm {

// Every object of a site that a frame shows (or just `only`), each by its ObjectMatcher.
// Shown: the area holds at least min_area_points points, or (organised frames) its centre lies
// inside the frame's view cone, so an area hidden by something close to the camera is still
// classified (and rejected as none of the known shapes).
class SiteClassifier {
 public:
  // Templates from a store, re-read by refresh(). Both must outlive the classifier.
  SiteClassifier(const Site& site, TemplateStore& store);
  // A fixed set of templates (recorded in memory, e.g. by an evaluation); they must outlive it.
  SiteClassifier(const Site& site, const std::vector<const Template*>& templates);

  // Re-reads the store if it changed and recomputes thresholds and weights; true if it did.
  bool refresh();

  [[nodiscard]] std::vector<Classification> classify(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                                     const std::optional<std::string>& only = std::nullopt) const;
  [[nodiscard]] Classification classify_object(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                               const ObjectSpec& object) const;
  // The object's ObjectMatcher::thresholds(); empty for an unknown object.
  [[nodiscard]] LabelThresholds thresholds(const std::string& object_id) const;
  // The matcher of an object with templates; nullptr for one without (or unknown).
  [[nodiscard]] const ObjectMatcher* matcher(const std::string& object_id) const;
  // Templates of all objects together.
  [[nodiscard]] std::size_t template_count() const;

 private:
  void build(const std::vector<const Template*>& templates);

  const Site& site_;
  TemplateStore* store_ = nullptr;
  std::map<std::string, ObjectMatcher> matchers_;
};

}  // namespace cbostm
