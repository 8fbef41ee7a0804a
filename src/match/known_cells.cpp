// The masks of visibility-aware matching.
#include "match/known_cells.hpp"

#include <algorithm>
#include <cmath>

namespace cbostm::detail {

Signature known_cells(const Signature& occupied, const CellSight& sight) {
  return occupied | sight.visible | sight.no_return;
}

bool matches_by_sight(const ObjectSpec& object, const std::vector<const Template*>& templates) {
  return object.visibility && !templates.empty() &&
         std::all_of(templates.begin(), templates.end(),
                     [&](const Template* t) { return t->sight && t->sight->size() == object.grid.cells(); });
}

std::optional<Signature> template_known(const Template& t) {
  if (!t.sight || t.sight->size() != t.bits.size()) return std::nullopt;
  return known_cells(t.bits, *t.sight);
}

Signature expected_seen(const std::vector<const Template*>& templates, std::size_t cells, double share) {
  std::vector<std::size_t> seen(cells, 0);
  std::size_t with_sight = 0;
  for (const Template* t : templates) {
    if (!t->sight || t->sight->size() != cells || t->bits.size() != cells) continue;
    ++with_sight;
    for (std::size_t i = 0; i < cells; ++i) seen[i] += t->bits.test(i) || t->sight->visible.test(i);
  }
  Signature out(cells);
  if (with_sight == 0) return out;
  const auto need = static_cast<std::size_t>(std::ceil(share * static_cast<double>(with_sight)));
  for (std::size_t i = 0; i < cells; ++i)
    if (seen[i] >= std::max<std::size_t>(need, 1)) out.set(i);
  return out;
}

}  // namespace cbostm::detail
