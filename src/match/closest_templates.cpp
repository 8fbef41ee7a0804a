#include <cbostm/match/closest_templates.hpp>

#include <cbostm/match/scoring.hpp>

namespace cbostm {

ClosestTemplates closest_templates(const ObjectMatcher& matcher, const Classification& c) {
  ClosestTemplates out;
  const Scoring scoring = matcher.object().scoring == Scoring::discriminative ? Scoring::agreement : matcher.object().scoring;
  const Signature* known = c.known.size() == c.signature.size() ? &c.known : nullptr;
  for (const Template* t : matcher.templates()) {
    if (t->bits.size() != c.signature.size()) continue;
    const bool best_label = t->label == c.best_match, runner_label = !c.runner_up.empty() && t->label == c.runner_up;
    if (!best_label && !runner_label) continue;
    const double s = match_score(c.signature, t->bits, scoring, nullptr, known);
    if (best_label && (!out.best || s > out.best_score)) out.best = t, out.best_score = s;
    if (runner_label && (!out.runner_up || s > out.runner_up_score)) out.runner_up = t, out.runner_up_score = s;
  }
  return out;
}

}  // namespace cbostm
