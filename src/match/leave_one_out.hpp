#pragma once
// The templates of an object matched among themselves, leave-one-out: what a genuine frame of a
// known state can be expected to score, and so the `auto` reject threshold (docs/method.md#rejection).
// Private to the matching component.
#include <cbostm/match/scoring.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cbostm::detail {

// How the templates of an object are matched among themselves, from all of them.
struct SelfMatch {
  bool shifted = false;
  bool by_sight = false;  // only the known cells count (matches_by_sight)
  double per_half_cell = 0.0;  // the shift penalty, in the score's units
  double one_cell = 0.0;
};

[[nodiscard]] SelfMatch self_match(const ObjectSpec& object, const std::vector<const Template*>& templates);

// Leave-one-out: how well does each template match its own label without itself? Those scores are
// what a genuine frame of a known state can be expected to reach.
struct LeaveOneOut {
  std::vector<double> scores;
  std::vector<const Template*> of;  // the template of each score
  double median = 0.0;
  double sigma = 0.0;  // robust spread (MAD scaled to sigma), floored at one voxel
  double one_cell = 0.0;  // what one voxel more or less is worth in the score
};

[[nodiscard]] LeaveOneOut same_label_leave_one_out(const ObjectSpec& object, const std::vector<const Template*>& templates,
                                                   const VoxelWeights* weights, const SelfMatch& how);

// The threshold below the leave-one-out scores; nullopt without any. `sigma_cells`: the least
// spread allowed, in cells.
[[nodiscard]] std::optional<double> threshold_below(const LeaveOneOut& loo, double sigma_cells = 1.0);

// The warning of auto_threshold_outlier, from scores already computed.
[[nodiscard]] std::optional<std::string> outlier_warning(const LeaveOneOut& loo, const ObjectSpec& object,
                                                         double sigma_cells = 1.0);

// A label's own templates are fewer, and of a tight shape often near-identical (an empty bracket),
// so they sample less of the noise a frame brings: its `auto` threshold allows two cells' spread.
constexpr double kOwnLabelSigmaCells = 2.0;

}  // namespace cbostm::detail
