#pragma once
// Which cells of an area a frame can tell about, and which an object's templates all saw: the
// masks of visibility-aware matching (docs/method.md#visibility). Private to matching.
#include <cbostm/core/visibility.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <optional>
#include <vector>

namespace cbostm::detail {

// Cells holding points, cells the rays reached and cells whose pixels returned nothing: a ray with
// no return says no surface that returns is there, which is what tells an open window's empty sash
// positions from a closed one's. Cells hidden by something in front, or out of view, are left out.
[[nodiscard]] Signature known_cells(const Signature& occupied, const CellSight& sight);

// Every template of the object carries its sight and the object has `visibility` on: matching
// counts only known cells, among the templates as for frames.
[[nodiscard]] bool matches_by_sight(const ObjectSpec& object, const std::vector<const Template*>& templates);

// A template's known cells when it stands in for a frame (leave-one-out); nullopt when it has no sight.
[[nodiscard]] std::optional<Signature> template_known(const Template& t);

// The cells seen (occupied or reached) in at least `share` of the templates: the cells a frame of
// any known state should see; an unseen one among them is hidden by something else.
[[nodiscard]] Signature expected_seen(const std::vector<const Template*>& templates, std::size_t cells,
                                      double share = 0.9);

}  // namespace cbostm::detail
