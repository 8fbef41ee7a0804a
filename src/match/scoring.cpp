// How a signature scores against a template, and the per-voxel weights of the discriminative score.
#include <cbostm/match/scoring.hpp>

#include "match/voxel_weights.hpp"

#include <algorithm>
#include <bit>

namespace cbostm {

namespace detail {

LabelOccupancy count_label_occupancy(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  const std::size_t n = object.grid.cells();
  LabelOccupancy c;
  c.occupied.assign(object.labels.size(), std::vector<double>(n, 0.0));
  c.templates.assign(object.labels.size(), 0);
  for (const Template* t : templates) {
    const auto it = std::find(object.labels.begin(), object.labels.end(), t->label);
    if (it == object.labels.end() || t->bits.size() != n) continue;
    const auto l = static_cast<std::size_t>(it - object.labels.begin());
    ++c.templates[l];
    for (std::size_t i = 0; i < n; ++i) c.occupied[l][i] += t->bits.test(i) ? 1.0 : 0.0;
  }
  return c;
}

VoxelWeights weights_from_occupancy(const LabelOccupancy& c) {
  const std::size_t n = c.occupied.empty() ? 0 : c.occupied.front().size();
  // A floor keeps every voxel in play, so a frame unlike every template (an obstruction) still
  // scores low wherever it differs.
  constexpr double kFloor = 0.02;
  VoxelWeights w(n, static_cast<float>(kFloor));
  std::size_t labels = 0;
  for (std::size_t count : c.templates) labels += count > 0;
  if (labels < 2) return w;
  for (std::size_t i = 0; i < n; ++i) {
    double mean = 0.0, sq = 0.0;
    for (std::size_t l = 0; l < c.templates.size(); ++l) {
      if (!c.templates[l]) continue;
      const double r = c.occupied[l][i] / static_cast<double>(c.templates[l]);
      mean += r;
      sq += r * r;
    }
    mean /= static_cast<double>(labels);
    w[i] = static_cast<float>(kFloor + std::max(0.0, sq / static_cast<double>(labels) - mean * mean));
  }
  return w;
}

}  // namespace detail

VoxelWeights learn_voxel_weights(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  return detail::weights_from_occupancy(detail::count_label_occupancy(object, templates));
}

double match_score(const Signature& s, const Signature& t, Scoring scoring, const VoxelWeights* weights,
                   const Signature* known) {
  if (s.size() != t.size() || s.size() == 0) return 0.0;
  if (known && known->size() != s.size()) known = nullptr;
  const auto& ws = s.words();
  const auto& wt = t.words();
  // Cells the frame could not see count for nothing, either way (docs/method.md#visibility).
  const auto mask = [&](std::size_t k) { return known ? known->words()[k] : ~std::uint64_t{0}; };
  const std::size_t tail = s.size() % 64;
  const auto in_range = [&](std::size_t k) {
    return k + 1 == ws.size() && tail ? (std::uint64_t{1} << tail) - 1 : ~std::uint64_t{0};
  };
  if (scoring == Scoring::jaccard) {
    std::size_t both = 0, either = 0;
    for (std::size_t k = 0; k < ws.size(); ++k) {
      both += static_cast<std::size_t>(std::popcount(ws[k] & wt[k] & mask(k)));
      either += static_cast<std::size_t>(std::popcount((ws[k] | wt[k]) & mask(k)));
    }
    return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
  }
  if (scoring == Scoring::discriminative && weights && weights->size() == s.size()) {
    // Visit only the differing bits: there are few of them when it matters.
    double total = 0.0;
    if (!known) {
      for (float w : *weights) total += w;
    } else {
      for (std::size_t k = 0; k < ws.size(); ++k)
        for (std::uint64_t x = mask(k) & in_range(k); x; x &= x - 1)
          total += (*weights)[k * 64 + static_cast<std::size_t>(std::countr_zero(x))];
    }
    double differ = 0.0;
    for (std::size_t k = 0; k < ws.size(); ++k)
      for (std::uint64_t x = (ws[k] ^ wt[k]) & mask(k); x; x &= x - 1)
        differ += (*weights)[k * 64 + static_cast<std::size_t>(std::countr_zero(x))];
    return total > 0.0 ? 1.0 - differ / total : 1.0;
  }
  if (!known) return static_cast<double>(agreeing_bits(s, t)) / static_cast<double>(s.size());
  std::size_t counted = 0, differ = 0;
  for (std::size_t k = 0; k < ws.size(); ++k) {
    counted += static_cast<std::size_t>(std::popcount(mask(k) & in_range(k)));
    differ += static_cast<std::size_t>(std::popcount((ws[k] ^ wt[k]) & mask(k)));
  }
  return counted == 0 ? 1.0 : 1.0 - static_cast<double>(differ) / static_cast<double>(counted);
}

}  // namespace cbostm
