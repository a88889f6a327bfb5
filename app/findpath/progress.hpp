// Progress on a terminal's standard error, nothing when quiet or when standard error is not a
// terminal: a one-line bar for counted work ("render [####      ] 10%, 120/1200 frames,
// 51 frames/s, 21 s left"), and a run's own line (simulated time against the duration, objects
// home, the engine's step, the time left). Each redraw fits the terminal's width as it is then,
// dropping details before the percentage and the time left.
#pragma once

#include <chrono>
#include <string>

#include "findpath/core/data.hpp"
#include "findpath/core/model.hpp"

namespace findpath {

class Progress {
 public:
  // label: "render"; unit: "frames".
  Progress(std::string label, long long total, std::string unit, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` of the total are finished (redrawn at most ten times a second).
  void update(long long done);
  // Clears the line.
  void finish();
  double seconds() const;

 private:
  std::string label_, unit_;
  long long total_;
  bool on_;
  int shown_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_;
};

// One run of a model, as the sample loop reports it.
class RunProgress {
 public:
  // label: the command ("validate"); faster: what would make the run faster, in the command's
  // words (said once if the run would take far beyond a few minutes, even on a pipe).
  RunProgress(std::string label, const Model& model, bool quiet, std::string faster);
  ~RunProgress();
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;

  // After each sample: the state there, and the step the engine takes now (seconds).
  void sample(const Data& data, double step);
  // Within a sample, after each of the engine's own steps: the time reached.
  void tick(double t);
  // Clears the line.
  void finish();

 private:
  void draw(double t, bool force);
  std::string label_, faster_;
  const Model& model_;
  bool on_, quiet_, warned_ = false;
  double step_ = 0.0;
  int home_ = 0, shown_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_;
};

}  // namespace findpath
