// cboscan's progress bar: on a terminal (a pseudo terminal here) count/total, percent, elapsed and
// ETA with at most ~10 redraws a second, fitted to the width with the file cut from the left;
// elsewhere a plain line every few seconds; nothing when quiet.
#include "progress.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <string>
#include <unistd.h>

namespace {

using ::testing::HasSubstr;

// Runs fn with fd 2 pointing at `fd`, then puts stderr back.
template <typename Fn>
void with_stderr(int fd, Fn&& fn) {
  std::fflush(stderr);
  const int saved = ::dup(2);
  ::dup2(fd, 2);
  fn();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = s.find(what); pos != std::string::npos; pos = s.find(what, pos + 1)) ++n;
  return n;
}

// What a run wrote to stderr while fn ran, stderr being a file (not a terminal).
template <typename Fn>
std::string stderr_of(Fn&& fn) {
  char name[] = "/tmp/cbostm-progress-XXXXXX";
  const int fd = ::mkstemp(name);
  EXPECT_GE(fd, 0);
  with_stderr(fd, fn);
  std::string out;
  ::lseek(fd, 0, SEEK_SET);
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  ::unlink(name);
  return out;
}

TEST(ProgressBar, PlainLinesWhenStderrIsNotATerminal) {
  const std::string out = stderr_of([] {
    cboscan::ProgressBar bar(3, "classifying", cboscan::ProgressBar::Output::automatic, std::chrono::milliseconds(0));
    for (int i = 0; i < 3; ++i) bar.tick("test/door_1/closed/r1_000007.pcd");
    bar.finish();
  });
  // One line per tick (the spacing is 0 here) and one at the end, no carriage returns or escapes.
  EXPECT_EQ(count(out, "\n"), 4U) << out;
  EXPECT_THAT(out, HasSubstr("cboscan: classifying 1/3 (33 %), elapsed 0:00, ETA 0:00: test/door_1/closed/r1_000007.pcd\n"));
  EXPECT_THAT(out, HasSubstr("cboscan: classifying 3/3 (100 %), elapsed 0:00\n"));
  EXPECT_EQ(out.find('\r'), std::string::npos);
  EXPECT_EQ(out.find('\x1b'), std::string::npos);
}

TEST(ProgressBar, NothingWhenQuiet) {
  const std::string out = stderr_of([] {
    cboscan::ProgressBar bar(3, "classifying", cboscan::ProgressBar::Output::none, std::chrono::milliseconds(0));
    for (int i = 0; i < 3; ++i) bar.tick("frame.pcd");
  });
  EXPECT_EQ(out, "");
}

TEST(ProgressLine, KeepsTheFileNameAt80ColumnsCutFromTheLeft) {
  const std::string item = "/data/site_b/test/extinguisher_301/obstructed/r2_000123.pcd";
  const std::string line = cboscan::progress_line("classifying", 120, 300, 12, item, 79);
  EXPECT_THAT(line, HasSubstr("120/300"));
  EXPECT_THAT(line, HasSubstr("r2_000123.pcd"));
  // At least 24 code points of the name are shown, led by the ellipsis.
  const auto at = line.find("\u2026");
  ASSERT_NE(at, std::string::npos) << line;
  EXPECT_GE(line.size() - at - 3, 24U) << line;
  // Room is made by dropping the elapsed time before the name is cut that far.
  EXPECT_EQ(line.find("elapsed"), std::string::npos) << line;
}

TEST(ProgressLine, NeverWiderThanTheTerminalAndNeverDropsTheName) {
  const std::string item = "train/door_1/closed/r1_000001.pcd";
  for (std::size_t columns : {20U, 40U, 60U, 79U, 119U, 200U}) {
    const std::string line = cboscan::progress_line("recording", 5, 10, 3, item, columns);
    std::size_t points = 0;
    for (unsigned char c : line) points += (c & 0xC0) != 0x80;
    EXPECT_LE(points, columns) << line;
    if (columns >= 40) {
      EXPECT_THAT(line, HasSubstr("000001.pcd")) << columns << ": " << line;
    }
    if (columns >= 119) {
      EXPECT_THAT(line, HasSubstr(item)) << line;
    }
  }
  EXPECT_EQ(cboscan::shorten_left("abcdef", 4), "\u2026def");
  EXPECT_EQ(cboscan::shorten_left("abc", 4), "abc");
  EXPECT_EQ(cboscan::shorten_left("\u00e9t\u00e9.pcd", 6), "\u2026\u00e9.pcd");  // code points, not bytes
}

TEST(ProgressBar, SilentOnAShortRunWhenStderrIsNotATerminal) {
  char name[] = "/tmp/cbostm-progress-XXXXXX";
  const int fd = ::mkstemp(name);
  ASSERT_GE(fd, 0);
  with_stderr(fd, [] {
    cboscan::ProgressBar bar(3, "classifying");
    for (int i = 0; i < 3; ++i) bar.tick("frame.pcd");
    bar.finish();
  });
  EXPECT_EQ(::lseek(fd, 0, SEEK_END), 0);
  ::close(fd);
  ::unlink(name);
}

TEST(ProgressBar, DrawsOnATerminalRateLimited) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0) GTEST_SKIP() << "no pseudo terminals here (/dev/pts not mounted)";
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  winsize wide{};
  wide.ws_col = 120;
  wide.ws_row = 40;
  ::ioctl(slave, TIOCSWINSZ, &wide);
  with_stderr(slave, [] {
    cboscan::ProgressBar bar(2000, "recording");
    for (int i = 0; i < 2000; ++i) bar.tick("train/door_1/closed/r1_000001.pcd");
    bar.finish();
  });
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(master, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(slave);
  ::close(master);

  EXPECT_THAT(out, HasSubstr("recording ["));
  EXPECT_THAT(out, HasSubstr("2000/2000 100%"));
  EXPECT_THAT(out, HasSubstr("elapsed 0:00"));
  EXPECT_THAT(out, HasSubstr("ETA 0:00"));
  EXPECT_THAT(out, HasSubstr("train/door_1/closed/r1_000001.pcd"));  // 120 columns: all of it
  // 2000 quick ticks: the first, the last and the final line, not 2000 redraws.
  EXPECT_LE(count(out, "\x1b[K"), 5U) << out;
  EXPECT_GE(count(out, "\x1b[K"), 2U) << out;
}

}  // namespace
