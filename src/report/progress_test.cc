#include "quadlab/report/progress.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace quadlab::report {
namespace {

// A temporary file to draw into (not a terminal).
struct TempFile {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("quadlab-progress-" + std::to_string(::getpid()) + ".txt");
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
  ~TempFile() {
    ::close(fd);
    std::filesystem::remove(path);
  }
  std::string text() const {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

ProgressOptions immediate(ProgressMode mode, int fd) {
  ProgressOptions o;
  o.mode = mode;
  o.fd = fd;
  o.show_after_s = 0.0;
  o.min_interval_s = 0.0;
  o.bar_width = 10;
  return o;
}

TEST(Progress, SilentWhenNotATerminal) {
  TempFile f;
  {
    Progress p("simulating", 10.0, immediate(ProgressMode::kAuto, f.fd));
    EXPECT_FALSE(p.enabled());
    for (int k = 0; k <= 10; ++k) p.update(k);
  }
  EXPECT_EQ(f.text(), "");
}

TEST(Progress, EnabledOnATerminalUnlessSwitchedOff) {
  int master = -1, slave = -1;
  ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
  {
    Progress p("x", 1.0, immediate(ProgressMode::kAuto, slave));
    EXPECT_TRUE(p.enabled());
    p.update(0.5);
  }
  char buf[512];
  const ssize_t n = ::read(master, buf, sizeof buf);
  ASSERT_GT(n, 0);
  EXPECT_NE(std::string(buf, static_cast<std::size_t>(n)).find("50 %"), std::string::npos);
  ::setenv("QUADLAB_NO_PROGRESS", "1", 1);
  EXPECT_FALSE(Progress("x", 1.0, immediate(ProgressMode::kAuto, slave)).enabled());
  ::unsetenv("QUADLAB_NO_PROGRESS");
  EXPECT_FALSE(Progress("x", 1.0, immediate(ProgressMode::kNever, slave)).enabled());
  ::close(master);
  ::close(slave);
}

TEST(Progress, DrawsAnOverwritingLineAndEndsIt) {
  TempFile f;
  {
    Progress p("simulating helix", 4.0, immediate(ProgressMode::kAlways, f.fd));
    p.update(1.0);
    p.update(2.0);
    p.finish();
    p.finish();  // idempotent
    p.update(3.0);  // ignored after finish
  }
  const std::string t = f.text();
  EXPECT_NE(t.find("\r\x1b[Ksimulating helix [##"), std::string::npos) << t;
  EXPECT_NE(t.find(" 25 %"), std::string::npos) << t;
  EXPECT_NE(t.find(" 50 %"), std::string::npos) << t;
  EXPECT_NE(t.find("100 %"), std::string::npos) << t;
  EXPECT_EQ(t.back(), '\n');
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 1);
}

TEST(Progress, NothingBeforeShowAfterSoShortRunsStayQuiet) {
  TempFile f;
  ProgressOptions o = immediate(ProgressMode::kAlways, f.fd);
  o.show_after_s = 3600.0;
  {
    Progress p("short", 1.0, o);
    p.update(0.5);
    p.update(1.0);
  }
  EXPECT_EQ(f.text(), "");
}

TEST(Progress, LineText) {
  Progress p("run", 10.0, immediate(ProgressMode::kNever, 2));
  EXPECT_EQ(p.line(5.0, 2.0), "run [#####\xC2\xB7\xC2\xB7\xC2\xB7\xC2\xB7\xC2\xB7]  50 %  2.0 s, about 2.0 s left");
  EXPECT_EQ(p.line(20.0, 130.0), "run [##########] 100 %  2 min 10 s");
  Progress open("open-ended", 0.0, immediate(ProgressMode::kNever, 2));
  EXPECT_EQ(open.line(3.0, 1.5), "open-ended  1.5 s");
}

}  // namespace
}  // namespace quadlab::report
