// The simulator's extinguisher area reaches down to a chair's seat. A chair pushed against the wall
// in front of the extinguisher is then read `obstructed`; with the area from 0.7 m only the chair's
// open back was in it, the extinguisher showing through, and some chairs passed for `present`
// (docs/patrol.md, "The chair in front of the extinguisher").
#include <cbostm/match/classifier.hpp>
#include <cbostm/match/recorder.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/synth/world.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

namespace cbostm::synth {
namespace {

constexpr const char* kObject = "extinguisher_301";

struct Frames {
  std::vector<SynthFrame> present_train, missing_train, present_test, missing_test, chairs;
};

SynthFrame render(const World& world, const std::string& label, int i, Split split, std::uint64_t seed,
                  const std::string& occluder = "") {
  FrameRequest req;
  req.object = kObject;
  req.label = label;
  req.robot = world.robots[static_cast<std::size_t>(i) % world.robots.size()].name;  // each robot's own mount bias
  req.seed = seed;
  req.split = split;
  req.sensor.width = 320;  // the patrol stream's size; keeps the test quick
  req.sensor.height = 240;
  req.person_probability = 0.0;
  std::mt19937_64 rng(seed);
  ObjectState state = sample_state(world.object(kObject), label, split, rng);
  if (!occluder.empty()) state.occluder = occluder;
  req.state = state;
  return render_object_frame(world, req);
}

Frames render_frames(const World& world) {
  Frames f;
  for (int i = 0; i < 9; ++i) {
    f.present_train.push_back(render(world, "present", i, Split::train, 100 + i));
    f.missing_train.push_back(render(world, "missing", i, Split::train, 200 + i));
    f.present_test.push_back(render(world, "present", i, Split::test, 300 + i));
    f.missing_test.push_back(render(world, "missing", i, Split::test, 400 + i));
  }
  for (int i = 0; i < 15; ++i) f.chairs.push_back(render(world, "obstructed", i, Split::test, 500 + i, "chair"));
  return f;
}

struct Score {
  int chairs_obstructed = 0;
  int genuine_right = 0;
  Score& operator+=(const Score& o) {
    chairs_obstructed += o.chairs_obstructed;
    genuine_right += o.genuine_right;
    return *this;
  }
};

// Records the train frames under `object` (as `cboscan record` would) and classifies the test frames.
Score classify_with(const ObjectSpec& object, const Frames& f) {
  std::vector<std::unique_ptr<Template>> owned;
  auto record = [&](const std::vector<SynthFrame>& frames, const std::string& label) {
    for (const SynthFrame& s : frames)
      owned.push_back(std::make_unique<Template>(
          record_template(s.frame, s.frame.W_T_S, object, label, s.truth.robot, "2026-12-18T00:00:00Z")));
  };
  record(f.present_train, "present");
  record(f.missing_train, "missing");
  std::vector<const Template*> templates;
  for (const auto& t : owned) templates.push_back(t.get());
  const ObjectMatcher matcher(object, templates);

  Score s;
  auto label_of = [&](const SynthFrame& frame) { return matcher.classify(frame.frame, frame.frame.W_T_S).label; };
  for (const SynthFrame& c : f.chairs) s.chairs_obstructed += label_of(c) == "obstructed";
  for (const SynthFrame& p : f.present_test) s.genuine_right += label_of(p) == "present";
  for (const SynthFrame& m : f.missing_test) s.genuine_right += label_of(m) == "missing";
  return s;
}

TEST(SynthExtinguisherArea, AChairInFrontIsReadObstructed) {
  Score now, before;
  for (const std::uint64_t seed : {2, 7, 14}) {  // three worlds: each robot's mount bias differs
    const World world = standard_world({"extinguisher"}, 3, seed);
    cbostm::test::TempDir dir;
    const Site site = load_site(dir.write("site.yaml", site_yaml(world)));
    const ObjectSpec& object = site.object(kObject);
    ASSERT_LE(object.area.center.z() - object.area.size.z() / 2.0, 0.4 + 1e-9) << "the area reaches a seat's height";

    const Frames frames = render_frames(world);
    now += classify_with(object, frames);
    // The same object with the area from 0.7 m, as before.
    ObjectSpec above_the_seat = object;
    above_the_seat.area.center.z() = 1.10;
    above_the_seat.area.size.z() = 0.8;
    above_the_seat.grid.nz = 10;
    before += classify_with(above_the_seat, frames);
  }
  // Measured: chairs 42 of 45 read obstructed (16 of 45 with the area from 0.7 m); present or
  // missing frames 53 of 54 right either way.
  EXPECT_GE(now.chairs_obstructed, 40) << "of 45 chairs";
  EXPECT_GT(now.chairs_obstructed, before.chairs_obstructed + 10);
  EXPECT_GE(now.genuine_right, 50) << "of 54 present or missing frames";
}

}  // namespace
}  // namespace cbostm::synth
