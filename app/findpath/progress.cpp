#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace findpath {

namespace {
constexpr int kBarWidth = 30;
}

Progress::Progress(std::string label, long long total, std::string unit, bool quiet)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      on_(!quiet && isatty(STDERR_FILENO)) {}

Progress::~Progress() {
  finish();
}

double Progress::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(long long done) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double s = seconds();
  const int filled =
      total_ > 0 ? static_cast<int>(kBarWidth * std::min(done, total_) / total_) : kBarWidth;
  std::fprintf(stderr, "\r%s [%s%s] %lld/%lld %s, %.3g %s/s, %.0f s left ", label_.c_str(),
               std::string(filled, '#').c_str(), std::string(kBarWidth - filled, ' ').c_str(), done,
               total_, unit_.c_str(), done / std::max(s, 1e-9), unit_.c_str(),
               done > 0 ? s * (total_ - done) / done : 0.0);
}

void Progress::finish() {
  if (!on_) return;
  std::fprintf(stderr, "\r%*s\r", 100, "");
  on_ = false;
}

}  // namespace findpath
