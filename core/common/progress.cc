#include "core/common/progress.h"

#include <unistd.h>

#include <cstdio>
#include <sstream>

namespace nicobench {

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::int64_t total, std::string unit)
    : Progress(std::move(label), total, std::move(unit), StderrIsTerminal()) {}

Progress::Progress(std::string label, std::int64_t total, std::string unit, bool enabled)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  if (!finished_ && enabled_) Finish();
}

double Progress::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

namespace {
std::string FormatDuration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  }
  return buffer;
}
}  // namespace

std::string Progress::Line() const {
  const std::int64_t done = done_.load();
  const double elapsed = ElapsedSeconds();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  std::ostringstream out;
  out << label_ << "  " << done << "/" << total_ << " " << unit_;
  char rate_text[32];
  std::snprintf(rate_text, sizeof rate_text, "%.1f", rate);
  out << "  " << rate_text << " " << unit_ << "/s";
  if (done < total_ && rate > 0) {
    out << "  ETA " << FormatDuration(static_cast<double>(total_ - done) / rate);
  } else {
    out << "  " << FormatDuration(elapsed);
  }
  return out.str();
}

void Progress::Advance(std::int64_t count) {
  done_.fetch_add(count);
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  Draw(false);
}

void Progress::Finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_) Draw(true);
}

void Progress::Draw(bool final_line) {
  std::fprintf(stderr, "\r\033[K%s%s", Line().c_str(), final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace nicobench
