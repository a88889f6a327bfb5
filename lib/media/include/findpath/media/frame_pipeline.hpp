// Frames out while the next ones render: PNG encoding on worker threads and H.264 encoding in an
// ffmpeg process, both fed through bounded queues, so the three overlap.
#pragma once

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "findpath/media/png.hpp"

namespace findpath {

class AtomicFile;
class PipedChild;

struct PipelineOptions {
  std::filesystem::path framesDir;  // empty: no PNG frames; else frame_00000.png, ...
  std::filesystem::path video;      // empty: no video; else H.264 yuv420p MP4
  int width = 0, height = 0;        // even, for yuv420p
  double fps = 30.0;
  int pngThreads = 1;
  int pngLevel = 1;
};

// Frames waiting per queue: enough to ride out a slow PNG (8 at most), few enough that the
// queues hold at most this many bytes (8 frames of 1280x720 RGB are 22 MB; one of 8192x8192 is
// 201 MB, and then one waits).
constexpr double kQueueBytes = 64.0 * 1024 * 1024;
size_t queuedFrames(int width, int height);

class FramePipeline {
 public:
  // Starts ffmpeg when a video is asked for. Throws MediaError (no ffmpeg, odd size, ...).
  explicit FramePipeline(const PipelineOptions& options);
  // Finishes what was queued (see finish()).
  ~FramePipeline();

  // Queues frame `index`; blocks while the queues are full. Frames must come in index order.
  void push(const Image& image, int index);
  // Waits for every frame to be written and closes the video (playable from here on). Throws
  // MediaError if a frame or the video failed.
  void finish();

 private:
  void pngWorker();
  void videoWorker();
  void fail(const std::string& why);

  PipelineOptions opt_;
  size_t depth_;
  std::unique_ptr<PipedChild> ffmpeg_;
  std::unique_ptr<AtomicFile> video_;
  std::mutex m_;
  std::condition_variable changed_;
  std::deque<std::pair<int, std::shared_ptr<const Image>>> pngQueue_, videoQueue_;
  bool closing_ = false, finished_ = false;
  std::string error_;
  std::vector<std::thread> workers_;
};

// The stream of a video file as ffprobe reports it.
struct VideoInfo {
  std::string codec, pixelFormat;
  int width = 0, height = 0, frames = 0;
  double duration = 0.0;
};
// Throws MediaError if ffprobe cannot read the file.
VideoInfo probeVideo(const std::filesystem::path& file);

}  // namespace findpath
