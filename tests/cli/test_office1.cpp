// A real frame: PCL's office1.pcd (Kinect, 640x480, binary_compressed, NaN holes) with the closed
// door in its back wall, against the site file in docs/examples/office1/.
#include <cbostm/match/classifier.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/match/recorder.hpp>

#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

const std::filesystem::path kOffice = std::filesystem::path(CBOSTM_EXTERNAL_DATA) / "pcl-test-kinect/office1.pcd";
const std::filesystem::path kSite = std::filesystem::path(CBOSTM_SOURCE_DIR) / "docs/examples/office1/site.yaml";

// The same room with the door open: the leaf's pixels (read off the RGB image) now see 1.5 m
// further, into the corridor behind.
cbostm::Frame opened(cbostm::Frame f) {
  for (std::uint32_t v = 165; v < 385; ++v)
    for (std::uint32_t u = 258; u < 360; ++u) {
      Eigen::Vector3f& p = f.points[v * f.width + u];
      if (p.allFinite()) p *= (p.z() + 1.5F) / p.z();
    }
  return f;
}

// Another stop: a few cm and a degree off, with fresh depth noise (sigma 1.4 mm * z^2).
cbostm::Frame revisited(cbostm::Frame f, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  f.W_T_S = f.W_T_S * cbostm::pose_from_xyz_rpy_deg({0.02 * n(rng), 0.02 * n(rng), 0.02 * n(rng)}, {n(rng), n(rng), n(rng)});
  for (auto& p : f.points)
    if (p.allFinite()) p *= static_cast<float>(1.0 + 0.0014 * p.z() * n(rng));
  return f;
}

TEST(Office1, ClassifiesTheRealClosedDoor) {
  if (!std::filesystem::exists(kOffice)) GTEST_SKIP() << kOffice << " not present";
  const cbostm::Site site = cbostm::load_site(kSite);
  const cbostm::ObjectSpec& door = site.object("office_door");
  const cbostm::Frame real = cbostm::read_frame(kOffice);
  ASSERT_EQ(real.points.size(), 640U * 480U);

  std::vector<cbostm::Template> templates;
  for (std::uint64_t s = 0; s < 3; ++s) {
    const auto closed = revisited(real, s);
    const auto open = revisited(opened(real), 100 + s);
    templates.push_back(cbostm::record_template(closed, closed.W_T_S, door, "closed", "", ""));
    templates.push_back(cbostm::record_template(open, open.W_T_S, door, "open", "", ""));
  }
  std::vector<const cbostm::Template*> ptrs;
  for (const auto& t : templates) ptrs.push_back(&t);
  EXPECT_GT(templates[0].points, 20000U);

  auto classify = [&](const cbostm::Frame& f) {
    const auto occ = cbostm::count_area_occupancy(f.points, f.W_T_S, door.area, door.grid);
    return cbostm::classify_signature(cbostm::signature_from_counts(occ.counts, door.min_points), occ.points_in_area,
                                      door, ptrs, 0.0);
  };
  const auto c = classify(real);
  EXPECT_EQ(c.label, "closed");
  EXPECT_GT(c.score, c.runner_up_score);
  for (std::uint64_t s = 0; s < 5; ++s) {
    EXPECT_EQ(classify(revisited(real, 1000 + s)).label, "closed") << s;
    EXPECT_EQ(classify(revisited(opened(real), 2000 + s)).label, "open") << s;
  }
}

TEST(Office1, CboscanClassifyRunsOnTheRealFrame) {
  if (!std::filesystem::exists(kOffice)) GTEST_SKIP() << kOffice << " not present";
  // The templates shipped beside the site file.
  const auto r = cbostm::test::run_command(std::string(CBOSTM_CBOSCAN) + " classify " + kOffice.string() + " --site " +
                                           kSite.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"object\":\"office_door\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"label\":\"closed\""), std::string::npos) << r.out;
}

}  // namespace
