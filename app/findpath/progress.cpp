#include "progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "findpath/core/format.hpp"

namespace findpath {

namespace {

constexpr int kBarWidth = 30;
// The narrowest bar worth drawing; below it the line drops details, then the bar.
constexpr int kMinBar = 8;
// A run that would take longer than this is said to be slow, with what would help.
constexpr double kSlowSeconds = 600.0;
// ... once it has run this long, so that the pace is known.
constexpr double kPaceSeconds = 3.0;

std::string bar(double fraction, int width) {
  const int filled = static_cast<int>(width * std::clamp(fraction, 0.0, 1.0));
  return "[" + std::string(filled, '#') + std::string(width - filled, ' ') + "]";
}

std::string duration(double s) {
  if (s < 120.0) return formatNumber(s, 2) + " s";
  if (s < 7200.0) return formatNumber(s / 60.0, 2) + " min";
  return formatNumber(s / 3600.0, 3) + " h";
}

// The width of the terminal on standard error, read at every redraw so that a resize is
// followed (an ioctl, a few times a second): its window size, else $COLUMNS, else 80.
int terminalColumns() {
  winsize ws{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  if (const char* env = std::getenv("COLUMNS")) {
    int columns = 0;
    const char* end = env + std::strlen(env);
    const auto [at, ec] = std::from_chars(env, end, columns);
    if (ec == std::errc() && at == end && columns > 0 && columns <= 10000) return columns;
  }
  return 80;
}

// "LABEL [####      ] 42%, DETAIL, ..., LEFT left" in fewer than `columns` columns (the last
// one is left free: a terminal wraps there). What does not fit goes by priority, never cut
// mid-number: a long label is shortened to half the line, the bar narrows to kMinBar,
// the details go from the last, then the bar, then the label; the percentage and the time left
// stay while they fit.
std::string fittedLine(const std::string& label, double fraction,
                       const std::vector<std::string>& details, const std::string& left,
                       int columns) {
  const int room = columns - 1;
  const std::string percent =
      std::to_string(static_cast<int>(std::floor(100.0 * std::clamp(fraction, 0.0, 1.0)))) + "%";
  const std::string name = shortenText(label, std::max(12, room / 2));
  auto tail = [&](size_t kept) {
    std::string t = percent;
    for (size_t k = 0; k < kept; ++k) t += ", " + details[k];
    return t + ", " + left + " left";
  };
  for (size_t kept = details.size() + 1; kept-- > 0;) {
    const std::string t = tail(kept);
    const int free = room - textColumns(name) - textColumns(t) - 4;
    if (free >= kMinBar) return name + " " + bar(fraction, std::min(free, kBarWidth)) + " " + t;
  }
  const std::string t = tail(0);
  const int free = room - textColumns(t) - 1;
  if (free >= 8) return shortenText(name, free) + " " + t;
  if (textColumns(t) <= room) return t;
  return textColumns(percent) <= room ? percent : "";
}

// Draws `line` over the one shown (`shown` columns), padding over what it leaves.
void show(const std::string& line, int& shown) {
  const int columns = textColumns(line);
  const int pad = std::max(0, std::min(shown, terminalColumns() - 1) - columns);
  std::fprintf(stderr, "\r%s%*s", line.c_str(), pad, "");
  shown = columns;
}

// Clears the line shown, leaving the cursor at its start.
void clear(int& shown) {
  std::fprintf(stderr, "\r%*s\r", std::max(0, std::min(shown, terminalColumns() - 1)), "");
  shown = 0;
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
  show(fittedLine(label_, total_ > 0 ? static_cast<double>(done) / total_ : 1.0,
                  {std::to_string(done) + "/" + std::to_string(total_) + " " + unit_,
                   formatNumber(done / std::max(s, 1e-9), 3) + " " + unit_ + "/s"},
                  duration(done > 0 ? s * (total_ - done) / done : 0.0), terminalColumns()),
       shown_);
}

void Progress::finish() {
  if (!on_) return;
  clear(shown_);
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
    if (on_) clear(shown_);
    std::fprintf(stderr,
                 "findpath: %s: at this pace the run needs about %s more (%s simulated of %s in "
                 "%s, step %s s)%s\n",
                 label_.c_str(), duration(left).c_str(), duration(t).c_str(), duration(T).c_str(),
                 duration(elapsed).c_str(), formatNumber(step_, 3).c_str(),
                 faster_.empty() ? "" : ("; faster: " + faster_).c_str());
  }
  if (!on_) return;
  show(fittedLine(label_, T > 0.0 ? t / T : 1.0,
                  {formatNumber(t, 4) + "/" + formatNumber(T, 4) + " s simulated",
                   std::to_string(home_) + "/" + std::to_string(model_.objectCount()) + " home",
                   "step " + formatNumber(step_, 3) + " s"},
                  t > 0.0 ? duration(left) : "?", terminalColumns()),
       shown_);
}

void RunProgress::finish() {
  if (!on_) return;
  clear(shown_);
  on_ = false;
}

}  // namespace findpath
