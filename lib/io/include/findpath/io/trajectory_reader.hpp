// A run's trajectory read back from its folder, one sample at a time (trajectory.csv, or
// trajectory.npy with time.npy, as TrajectoryFile wrote them), so that reading a trajectory of
// 100,000 objects never holds more than one of its samples.
#pragma once

#include <filesystem>
#include <fstream>
#include <vector>

#include "findpath/core/points.hpp"

namespace findpath {

class TrajectoryReader {
 public:
  // Opens DIR/trajectory.npy (and time.npy), else DIR/trajectory.csv, of a run of `objects`
  // objects. Throws OutputError naming the file where neither is there or one is not what
  // TrajectoryFile writes.
  TrajectoryReader(const std::filesystem::path& dir, int objects);
  int samples() const { return static_cast<int>(time_.size()); }
  const std::vector<double>& time() const { return time_; }
  // Positions, velocities and controls of sample s (0 <= s < samples()), n x 3 each.
  void read(int s, Points& x, Points& v, Points& u);
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::ifstream in_;
  bool npy_ = false;
  int n_;
  std::streamoff data_ = 0;           // npy: where the samples start
  std::vector<std::streamoff> rows_;  // csv: where each sample's first row starts
  std::vector<double> time_;
  std::vector<double> buffer_;
};

}  // namespace findpath
