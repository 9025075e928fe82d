#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>

namespace lchf::cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void onInterrupt(int) { g_interrupted.store(true); }

}  // namespace

ProgressBar::ProgressBar() : start_(std::chrono::steady_clock::now()), terminal_(isatty(STDERR_FILENO) == 1) {
  g_interrupted.store(false);
  std::signal(SIGINT, onInterrupt);
}

ProgressBar::~ProgressBar() {
  std::signal(SIGINT, SIG_DFL);
  if (drew_ && terminal_) std::fputc('\n', stderr);
}

bool ProgressBar::cancelled() const { return g_interrupted.load(); }

void ProgressBar::report(const std::string& stage, long done, long total) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!terminal_) {
    // A log, not a terminal: a whole line when the stage changes and at every tenth of it,
    // never a carriage return (a training log was one 10 kB line of redrawn bars).
    const long tenth = total > 0 ? 10 * std::clamp(done, 0L, total) / total : 0;
    if (stage == logged_stage_ && tenth == logged_tenth_) return;
    logged_stage_ = stage, logged_tenth_ = tenth;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "%s %ld/%ld (%ld%%), %.1f s elapsed\n", stage.c_str(), done, total, 10 * tenth, elapsed);
    std::fflush(stderr);
    return;
  }
  if (done < total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double fraction = total > 0 ? static_cast<double>(done) / total : 0.0;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int width = 30, filled = static_cast<int>(fraction * width);
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = '\0';
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r%s [%s] %ld/%ld  %.1f s elapsed, %.1f s left ", stage.c_str(), bar, done, total, elapsed, eta);
  std::fflush(stderr);
  drew_ = true;
}

}  // namespace lchf::cli
