#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "findpath/core/format.hpp"

namespace findpath {

namespace {

constexpr int kBarWidth = 30;
// A run that would take longer than this is said to be slow, with what would help.
constexpr double kSlowSeconds = 600.0;
// ... once it has run this long, so that the pace is known.
constexpr double kPaceSeconds = 3.0;

std::string bar(double fraction) {
  const int filled = static_cast<int>(kBarWidth * std::clamp(fraction, 0.0, 1.0));
  return "[" + std::string(filled, '#') + std::string(kBarWidth - filled, ' ') + "]";
}

std::string duration(double s) {
  if (s < 120.0) return formatNumber(s, 2) + " s";
  if (s < 7200.0) return formatNumber(s / 60.0, 2) + " min";
  return formatNumber(s / 3600.0, 3) + " h";
}

}  // namespace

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
  std::fprintf(stderr, "\r%s %s %lld/%lld %s, %.3g %s/s, %.0f s left ", label_.c_str(),
               bar(total_ > 0 ? static_cast<double>(done) / total_ : 1.0).c_str(), done, total_,
               unit_.c_str(), done / std::max(s, 1e-9), unit_.c_str(),
               done > 0 ? s * (total_ - done) / done : 0.0);
}

void Progress::finish() {
  if (!on_) return;
  std::fprintf(stderr, "\r%*s\r", 100, "");
  on_ = false;
}

RunProgress::RunProgress(std::string label, const Model& model, bool quiet, std::string faster)
    : label_(std::move(label)),
      faster_(std::move(faster)),
      model_(model),
      on_(!quiet && isatty(STDERR_FILENO)),
      quiet_(quiet) {}

RunProgress::~RunProgress() {
  finish();
}

void RunProgress::sample(const Data& d, double step) {
  step_ = step;
  const auto now = std::chrono::steady_clock::now();
  // Counted only where the line is drawn: a pass over the objects, a few times a second.
  if (on_ && now - last_ >= std::chrono::milliseconds(250)) {
    home_ = 0;
    for (int i = 0; i < model_.objectCount(); ++i) {
      home_ += (d.x.row(i) - model_.targetCenter().row(i)).squaredNorm() <=
               model_.targetRadius()(i) * model_.targetRadius()(i);
    }
  }
  draw(d.t, false);
}

void RunProgress::tick(double t) {
  draw(t, false);
}

void RunProgress::draw(double t, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double T = model_.duration();
  const double left = t > 0.0 ? elapsed * (T - t) / t : 0.0;
  if (!warned_ && !quiet_ && elapsed >= kPaceSeconds && t > 0.0 && left > kSlowSeconds) {
    warned_ = true;
    if (on_) std::fprintf(stderr, "\r%*s\r", 110, "");
    std::fprintf(stderr,
                 "findpath: %s: at this pace the run needs about %s more (%s simulated of %s in "
                 "%s, step %s s)%s\n",
                 label_.c_str(), duration(left).c_str(), duration(t).c_str(), duration(T).c_str(),
                 duration(elapsed).c_str(), formatNumber(step_, 3).c_str(),
                 faster_.empty() ? "" : ("; faster: " + faster_).c_str());
  }
  if (!on_) return;
  std::fprintf(stderr, "\r%s %s %s/%s s simulated, %d/%d home, step %s s, %s left ", label_.c_str(),
               bar(T > 0.0 ? t / T : 1.0).c_str(), formatNumber(t, 4).c_str(),
               formatNumber(T, 4).c_str(), home_, model_.objectCount(),
               formatNumber(step_, 3).c_str(), t > 0.0 ? duration(left).c_str() : "?");
}

void RunProgress::finish() {
  if (!on_) return;
  std::fprintf(stderr, "\r%*s\r", 110, "");
  on_ = false;
}

}  // namespace findpath
