#include <cbostm/core/hinge.hpp>

#include <algorithm>
#include <cmath>

namespace cbostm {

std::optional<std::string> Hinge::label_at(double deg) const {
  if (angles.empty()) return std::nullopt;
  const auto nearest = std::min_element(angles.begin(), angles.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.second - deg) < std::abs(b.second - deg);
  });
  return nearest->first;
}

}  // namespace cbostm
