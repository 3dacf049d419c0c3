#include "quadlab/report/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace quadlab::report {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n <= 0) return;  // a broken terminal must not stop the computation
    off += static_cast<std::size_t>(n);
  }
}

std::string duration_text(double s) {
  if (s < 60.0) return fmt::format("{:.1f} s", s);
  const int m = static_cast<int>(s / 60.0);
  return fmt::format("{} min {:02d} s", m, static_cast<int>(s - 60.0 * m));
}

}  // namespace

Progress::Progress(std::string label, double total, ProgressOptions options)
    : label_(std::move(label)), total_(total), opt_(options) {
  switch (opt_.mode) {
    case ProgressMode::kAlways: enabled_ = true; break;
    case ProgressMode::kNever: enabled_ = false; break;
    case ProgressMode::kAuto: {
      const char* off = std::getenv("QUADLAB_NO_PROGRESS");
      enabled_ = ::isatty(opt_.fd) == 1 && (off == nullptr || *off == '\0');
      break;
    }
  }
  opt_.bar_width = std::clamp(opt_.bar_width, 5, 80);
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

std::string Progress::line(double done, double elapsed_s) const {
  if (!(std::isfinite(total_) && total_ > 0.0)) {
    return fmt::format("{}  {}", label_, duration_text(elapsed_s));
  }
  const double f = std::clamp(done / total_, 0.0, 1.0);
  const int full = static_cast<int>(std::floor(f * opt_.bar_width));
  std::string bar(static_cast<std::size_t>(full), '#');
  for (int k = full; k < opt_.bar_width; ++k) bar += "\xC2\xB7";  // middle dot
  std::string s = fmt::format("{} [{}] {:3.0f} %  {}", label_, bar, 100.0 * f, duration_text(elapsed_s));
  if (f > 0.02 && f < 1.0) s += fmt::format(", about {} left", duration_text(elapsed_s * (1.0 - f) / f));
  return s;
}

void Progress::draw(double done, bool final) {
  const std::string text = line(done, seconds_since(start_));
  write_all(opt_.fd, "\r\x1b[K" + text + (final ? "\n" : ""));
  drawn_ = true;
  last_draw_ = std::chrono::steady_clock::now();
}

void Progress::update(double done) {
  if (!enabled_ || finished_) return;
  last_done_ = std::isfinite(done) ? done : last_done_;
  if (seconds_since(start_) < opt_.show_after_s) return;
  if (drawn_ && seconds_since(last_draw_) < opt_.min_interval_s) return;
  draw(last_done_, false);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_ && drawn_) draw(std::isfinite(total_) && total_ > 0.0 ? total_ : last_done_, true);
}

}  // namespace quadlab::report
