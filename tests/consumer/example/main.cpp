// Classifies one synthetic area against two templates through the installed package.
#include <cbostm/classifier.hpp>
#include <cbostm/occupancy.hpp>
#include <cbostm/version.hpp>

#include <cstdio>

int main() {
  cbostm::ObjectSpec object;
  object.id = "box_1";
  object.model = "box";
  object.area.size = {1.0, 1.0, 1.0};
  object.grid = {4, 4, 4};
  object.labels = {"empty", "full"};

  // Points filling the lower half of the area.
  std::vector<Eigen::Vector3f> points;
  for (float x = -0.45F; x < 0.5F; x += 0.1F)
    for (float y = -0.45F; y < 0.5F; y += 0.1F)
      for (float z = -0.45F; z < 0.0F; z += 0.1F) points.emplace_back(x, y, z);

  const auto occ = cbostm::count_area_occupancy(points, Eigen::Isometry3d::Identity(), object.area, object.grid);
  cbostm::Template empty, full;
  empty.object_id = full.object_id = object.id;
  empty.label = "empty";
  full.label = "full";
  empty.bits = cbostm::Signature(object.grid.cells());
  full.bits = cbostm::signature_from_counts(occ.counts, 1);
  const auto c = cbostm::classify_signature(full.bits, occ.points_in_area, object, {&empty, &full}, 0.0);
  std::printf("cbostm %s: %s (score %.2f, %zu points)\n", CBOSTM_VERSION, c.label.c_str(), c.score, c.points);
  return c.label == "full" && c.score == 1.0 ? 0 : 1;
}
