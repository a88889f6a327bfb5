// PNG round trip and the video the pipeline writes, read back with ffprobe.
#include <catch2/catch.hpp>
#include <filesystem>

#include "findpath/media/frame_pipeline.hpp"
#include "findpath/media/png.hpp"

using namespace findpath;

namespace {

Image gradient(int w, int h, int shift) {
  Image img{w, h, std::vector<std::uint8_t>(static_cast<size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.rgb.data() + 3 * (y * w + x);
      p[0] = static_cast<std::uint8_t>((x + shift) % 256);
      p[1] = static_cast<std::uint8_t>(y % 256);
      p[2] = static_cast<std::uint8_t>((x * y) % 256);
    }
  }
  return img;
}

}  // namespace

TEST_CASE("PNG files read back to the same pixels at every compression level", "[media][png]") {
  const auto dir = std::filesystem::temp_directory_path() / "findpath_png_test";
  std::filesystem::create_directories(dir);
  const Image img = gradient(97, 31, 3);
  for (int level : {0, 1, 6, 9}) {
    writePng(dir / "x.png", img, level);
    const Image back = readPng(dir / "x.png");
    CHECK(back.width == 97);
    CHECK(back.height == 31);
    CHECK(back.rgb == img.rgb);
  }
  CHECK_FALSE(std::filesystem::exists(dir / "x.png.part"));
  CHECK_THROWS_AS(readPng(dir / "missing.png"), MediaError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("The pipeline writes every frame and an H.264 yuv420p video of the right length",
          "[media][video]") {
  const auto dir = std::filesystem::temp_directory_path() / "findpath_video_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "frames");
  PipelineOptions opt;
  opt.framesDir = dir / "frames";
  opt.video = dir / "clip.mp4";
  opt.width = 64;
  opt.height = 48;
  opt.fps = 30;
  opt.pngThreads = 2;
  {
    FramePipeline pipeline(opt);
    for (int k = 0; k < 45; ++k) pipeline.push(gradient(64, 48, 4 * k), k);
    pipeline.finish();
  }
  int frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "frames"))
    frames += e.path().extension() == ".png";
  CHECK(frames == 45);
  CHECK(readPng(dir / "frames" / "frame_00044.png").rgb == gradient(64, 48, 4 * 44).rgb);
  const VideoInfo info = probeVideo(dir / "clip.mp4");
  CHECK(info.codec == "h264");
  CHECK(info.pixelFormat == "yuv420p");
  CHECK(info.width == 64);
  CHECK(info.height == 48);
  CHECK(info.frames == 45);
  CHECK(info.duration == Approx(1.5).margin(0.05));
  CHECK_FALSE(std::filesystem::exists(dir / "clip.mp4.part"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("An odd size for a video is refused before anything is written", "[media][video]") {
  PipelineOptions opt;
  opt.video = std::filesystem::temp_directory_path() / "findpath_odd.mp4";
  opt.width = 65;
  opt.height = 48;
  CHECK_THROWS_WITH(FramePipeline(opt), Catch::Contains("even dimensions"));
  CHECK_FALSE(std::filesystem::exists(opt.video));
}
