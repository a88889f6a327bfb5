#include "findpath/media/frame_pipeline.hpp"

#include "findpath/io/output.hpp"
#include "process.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace findpath {

namespace {

std::string quoted(const std::filesystem::path& p) {
  std::string out = "'";
  for (char c : p.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string frameName(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05d.png", index);
  return buf;
}

}  // namespace

size_t queuedFrames(int width, int height) {
  const double frame = 3.0 * width * height;
  return static_cast<size_t>(std::clamp(kQueueBytes / frame, 1.0, 8.0));
}

FramePipeline::FramePipeline(const PipelineOptions& options)
    : opt_(options), depth_(queuedFrames(options.width, options.height)) {
  if (!opt_.video.empty()) {
    if (opt_.width % 2 != 0 || opt_.height % 2 != 0) {
      throw MediaError("video: H.264 in yuv420p needs even dimensions, got " +
                       std::to_string(opt_.width) + "x" + std::to_string(opt_.height));
    }
    if (std::system("command -v ffmpeg > /dev/null 2>&1") != 0) {
      throw MediaError(
          "video: ffmpeg is not installed (apt-get install ffmpeg), or use --no-video");
    }
    video_ = std::make_unique<AtomicFile>(opt_.video);
    std::ostringstream cmd;
    cmd << "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " << opt_.width << "x"
        << opt_.height << " -r " << opt_.fps
        << " -i - -c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p -movflags +faststart"
        << " -f mp4 " << quoted(video_->temp());
    ffmpeg_ = std::make_unique<PipedChild>(cmd.str());
    if (ffmpeg_->stream() == nullptr) throw MediaError("video: cannot start ffmpeg");
    workers_.emplace_back(&FramePipeline::videoWorker, this);
  }
  if (!opt_.framesDir.empty()) {
    for (int k = 0; k < std::max(1, opt_.pngThreads); ++k) {
      workers_.emplace_back(&FramePipeline::pngWorker, this);
    }
  }
}

FramePipeline::~FramePipeline() {
  try {
    finish();
  } catch (const MediaError&) {
    // The owner that cared called finish() itself and saw the error.
  }
}

void FramePipeline::fail(const std::string& why) {
  std::lock_guard lock(m_);
  if (error_.empty()) error_ = why;
  changed_.notify_all();
}

void FramePipeline::push(const Image& image, int index) {
  auto shared = std::make_shared<const Image>(image);
  std::unique_lock lock(m_);
  changed_.wait(lock, [&] {
    return !error_.empty() || (pngQueue_.size() < depth_ && videoQueue_.size() < depth_);
  });
  if (!error_.empty()) throw MediaError(error_);
  if (!opt_.framesDir.empty()) pngQueue_.emplace_back(index, shared);
  if (ffmpeg_) videoQueue_.emplace_back(index, shared);
  changed_.notify_all();
}

void FramePipeline::pngWorker() {
  for (;;) {
    std::pair<int, std::shared_ptr<const Image>> job;
    {
      std::unique_lock lock(m_);
      changed_.wait(lock, [&] { return closing_ || !pngQueue_.empty(); });
      if (pngQueue_.empty()) return;
      job = std::move(pngQueue_.front());
      pngQueue_.pop_front();
      changed_.notify_all();
    }
    try {
      writePng(opt_.framesDir / frameName(job.first), *job.second, opt_.pngLevel);
    } catch (const MediaError& e) {
      fail(e.what());
      return;
    }
  }
}

void FramePipeline::videoWorker() {
  for (;;) {
    std::shared_ptr<const Image> img;
    {
      std::unique_lock lock(m_);
      changed_.wait(lock, [&] { return closing_ || !videoQueue_.empty(); });
      if (videoQueue_.empty()) return;
      img = std::move(videoQueue_.front().second);
      videoQueue_.pop_front();
      changed_.notify_all();
    }
    if (std::fwrite(img->rgb.data(), 1, img->rgb.size(), ffmpeg_->stream()) != img->rgb.size()) {
      fail("video: ffmpeg stopped taking frames (see its message above)");
      return;
    }
  }
}

void FramePipeline::finish() {
  {
    std::lock_guard lock(m_);
    if (finished_) return;
    finished_ = true;
    closing_ = true;
    changed_.notify_all();
  }
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  if (ffmpeg_) {
    const int status = ffmpeg_->close();
    ffmpeg_.reset();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      video_->discard();
      if (error_.empty())
        error_ = "video: ffmpeg failed (exit status " + std::to_string(status) + ")";
    } else {
      try {
        video_->commit();
      } catch (const OutputError& e) {
        if (error_.empty()) error_ = e.what();
      }
    }
  }
  if (!error_.empty()) throw MediaError(error_);
}

VideoInfo probeVideo(const std::filesystem::path& file) {
  const std::string cmd =
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames:format=duration "
      "-of default=noprint_wrappers=1 " +
      quoted(file) + " 2>/dev/null";
  int status = 0;
  const std::string out = captureCommand(cmd, status);
  if (status != 0 || out.empty()) throw MediaError(file.string() + ": ffprobe cannot read it");
  VideoInfo info;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "codec_name") info.codec = value;
    if (key == "pix_fmt") info.pixelFormat = value;
    if (key == "width") info.width = std::stoi(value);
    if (key == "height") info.height = std::stoi(value);
    if (key == "nb_read_frames") info.frames = std::stoi(value);
    if (key == "duration") info.duration = std::stod(value);
  }
  return info;
}

}  // namespace findpath
