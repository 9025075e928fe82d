#include "progress_bar.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>

namespace lchf::cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void onInterrupt(int) { g_interrupted.store(true); }

}  // namespace

ProgressBar::ProgressBar() : start_(std::chrono::steady_clock::now()) {
  g_interrupted.store(false);
  std::signal(SIGINT, onInterrupt);
}

ProgressBar::~ProgressBar() {
  std::signal(SIGINT, SIG_DFL);
  if (drew_) std::fputc('\n', stderr);
}

bool ProgressBar::cancelled() const { return g_interrupted.load(); }

void ProgressBar::report(const std::string& stage, long done, long total) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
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
