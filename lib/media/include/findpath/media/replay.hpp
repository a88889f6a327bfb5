// The run in 3D on its page: DIR/replay/ holds three.js (copied from Debian's libjs-three, so
// that the page opens from file:// with no network), the page's script, and data.js, the run's
// samples read back from DIR's trajectory file, positions quantized to 16 bits over the box the
// objects moved in, speeds and |u| to 16 bits up to their largest, and thinned in time to keep
// within a budget of bytes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "findpath/core/model.hpp"
#include "findpath/core/validation.hpp"

namespace findpath {

// A camera as render frames it: its eye, where it looks, its up and its vertical field of view.
struct ReplayCamera {
  std::string name;
  Eigen::Vector3d eye = Eigen::Vector3d::Zero(), target = Eigen::Vector3d::Zero(),
                  up = Eigen::Vector3d::UnitZ();
  double fovY = 35.0;  // degrees
};

// Where render's poster was drawn from: the page's "poster" preset uses render's own
// world-to-clip matrix, so that it shows each object at the poster's pixel.
struct ReplayPoster {
  ReplayCamera camera;
  Eigen::Matrix4d viewProjection = Eigen::Matrix4d::Identity();
  int width = 0, height = 0;  // the poster's pixels
  double t = 0.0;             // the time it shows, s
};

// How render draws the run, for the page to draw it the same.
struct ReplayLook {
  bool crowd = false;  // coloured by progress to the target, no names or targets drawn
  std::vector<std::array<float, 3>> objectColours;    // by object (few objects)
  std::vector<std::array<float, 3>> progressColours;  // a crowd's, from start to arrived
  std::vector<ReplayCamera> cameras;                  // iso, top, side, the scenario's views
  std::optional<ReplayPoster> poster;
  std::vector<ContactEvent> contacts;  // Bullet's, where it judged the run
  // By object: when it arrived for good (report.json's time_to_target), or none.
  std::vector<std::optional<double>> timeToTarget;
};

// What the replay holds, for the page to say.
struct ReplaySummary {
  double bytes = 0.0;     // DIR/replay/, all files
  int samples = 0;        // in data.js
  int written = 0;        // in the trajectory file
  double quantum = 0.0;   // the quantization step of the positions, scene units
  std::string subsample;  // empty, or how the samples were thinned and why
};

// The bytes data.js may take for a run of this many objects: 40 MB up to 10,000 objects, then
// 1,550 bytes more an object, to at most 180 MB (a 100,000-object page within 200 MB).
double replayBudget(int objects);

// The samples data.js keeps of `written` (10 bytes an object each, 13.3 in base64): all within
// the budget, else as many as fit, evenly spread (to the nearest sample), the first and the last
// always.
std::vector<int> replaySamples(int written, int objects);

// Writes DIR/replay/ from DIR's trajectory file; each file through a temporary renamed into
// place. Throws MediaError (three.js missing) or OutputError (the trajectory unreadable, the
// folder unwritable).
ReplaySummary writeReplay(const std::filesystem::path& dir, const Model& model,
                          const ReplayLook& look);

}  // namespace findpath
