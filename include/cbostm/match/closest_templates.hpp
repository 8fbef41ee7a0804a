#pragma once
// Which templates a classification came closest to: the best one of the winning template label
// and the best of the runner-up's, for pictures and reports that put the frame's cells beside them.
#include <cbostm/match/classification.hpp>
#include <cbostm/match/object_matcher.hpp>
#include <cbostm/match/template_store.hpp>

namespace cbostm {

struct ClosestTemplates {
  const Template* best = nullptr;       // of label c.best_match; nullptr if the matcher has none
  const Template* runner_up = nullptr;  // of label c.runner_up; nullptr if none
  double best_score = 0.0, runner_up_score = 0.0;
};

// Scores every template of the two labels against c.signature (as matched: at c.shift, over
// c.known) with the object's score (the agreement score stands in for the discriminative one,
// whose weights stay inside the matcher), and keeps the highest of each label.
[[nodiscard]] ClosestTemplates closest_templates(const ObjectMatcher& matcher, const Classification& c);

}  // namespace cbostm
