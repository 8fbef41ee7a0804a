// cboscan's progress bar: silent when stderr is not a terminal, and on a terminal (a pseudo
// terminal here) it shows count/total, percent, elapsed and ETA with at most ~10 redraws a second.
#include "progress.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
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

TEST(ProgressBar, SilentWhenStderrIsNotATerminal) {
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
  // 2000 quick ticks: the first, the last and the final line, not 2000 redraws.
  EXPECT_LE(count(out, "\x1b[K"), 5U) << out;
  EXPECT_GE(count(out, "\x1b[K"), 2U) << out;
}

}  // namespace
