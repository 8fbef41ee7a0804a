// File names and labels with bytes that are not UTF-8 or that hold a newline: --json output stays
// valid JSON and an error stays one line.
#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace {

using cbostm::test::run_command;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;

// Python's json module refuses invalid UTF-8 and unescaped control characters.
const std::string kJsonCheck = " | python3 -c 'import json, sys; json.loads(sys.stdin.buffer.read().decode(\"utf-8\"))'";

TEST(HostileNames, MetricsJsonIsValidWithLatin1Labels) {
  TempDir dir;
  dir.write("p.csv", "model,truth,predicted\ndoor,ferm\xe9,ferm\xe9\ndoor,ouvert,ferm\xe9\ndoor,\xff\xfe,ouvert\n");
  // In parentheses: run_command's redirections (stdin from /dev/null) must not reach the pipe.
  const auto r = run_command("(" + kCboscan + " metrics --json " + (dir / "p.csv").string() + kJsonCheck + ")");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(HostileNames, AnErrorNamingAFileWithANewlineIsOneLine) {
  TempDir dir;
  const auto csv = dir.write("bad\nname.csv", "model,truth\n");
  const auto r = run_command(kCboscan + " metrics '" + csv.string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("bad\\nname.csv"), std::string::npos) << r.err;
}

}  // namespace
