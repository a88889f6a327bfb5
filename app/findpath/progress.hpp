// A one-line progress bar on a terminal's standard error ("render [####      ] 120/1200 frames,
// 51 frames/s, 21 s left"); nothing when quiet or when standard error is not a terminal.
#pragma once

#include <chrono>
#include <string>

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
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_;
};

}  // namespace findpath
