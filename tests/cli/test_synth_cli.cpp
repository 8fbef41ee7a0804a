// cboscan synth's area and occluder flags (docs/simulator.md): what they write, and the messages
// for values that make no sense.
#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace {

using cbostm::test::run_command;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string synth(const std::filesystem::path& out, const std::string& flags) {
  return kCboscan + " synth --out '" + out.string() + "' --scenes extinguisher --train 0 --test 1 --width 80 --height 60 " +
         flags;
}

TEST(SynthCli, TightAreasAndLineOfSightOccluders) {
  const TempDir dir;
  const auto r = run_command(synth(dir / "los", "--areas tight --occluders line-of-sight --occluder-distance 0.3,0.9"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string info = slurp(dir / "los/synth.yaml");
  EXPECT_NE(info.find("areas: tight\noccluders: line-of-sight\noccluder_distance: [0.3, 0.9]"), std::string::npos)
      << info;
  EXPECT_NE(slurp(dir / "los/site.yaml").find("size: [0.45, 0.35, 0.8]"), std::string::npos);
  const std::string truth = slurp(dir / "los/test/extinguisher_301/obstructed/r1_000002.truth.yaml");
  EXPECT_NE(truth.find("\noccluder_distance: "), std::string::npos) << truth;
  EXPECT_NE(truth.find("\nhidden_share: "), std::string::npos) << truth;
}

TEST(SynthCli, RefusesOccluderDistancesThatMakeNoSense) {
  const TempDir dir;
  auto r = run_command(synth(dir / "a", "--occluder-distance 0.2,0.6"));  // in-area is the default
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("line-of-sight"), std::string::npos) << r.err;
  r = run_command(synth(dir / "b", "--occluders line-of-sight --occluder-distance 0.6,0.2"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("MIN <= MAX"), std::string::npos) << r.err;
  r = run_command(synth(dir / "c", "--occluders line-of-sight --occluder-distance 0.6"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("MIN,MAX"), std::string::npos) << r.err;
  r = run_command(synth(dir / "d", "--areas loose"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

}  // namespace
