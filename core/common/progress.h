// A progress line for long work: "label  done/total  rate/s  ETA", redrawn in place on a
// terminal at most ~5 times a second, and silent when stderr is not a terminal (CI, pipes).
// Advance() may be called from several threads.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace nicobench {

class Progress {
 public:
  // @param unit  what is counted ("trials", "epochs", ...), shown after the rate.
  // @param enabled  defaults to "stderr is a terminal".
  Progress(std::string label, std::int64_t total, std::string unit);
  Progress(std::string label, std::int64_t total, std::string unit, bool enabled);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(std::int64_t count = 1);
  // Prints the final line (with total time) and ends it with a newline.
  void Finish();

  std::int64_t done() const { return done_.load(); }
  double ElapsedSeconds() const;

  // The line as it would be drawn now; exposed for tests.
  std::string Line() const;

 private:
  void Draw(bool final_line);

  std::string label_;
  std::int64_t total_;
  std::string unit_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<std::int64_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex draw_mutex_;
};

// True when stderr is a terminal.
bool StderrIsTerminal();

}  // namespace nicobench
