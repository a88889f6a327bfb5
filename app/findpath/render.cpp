// findpath render: a run drawn off-screen (OSMesa or EGL, no display) into PNG frames, an H.264
// video and a poster of the whole paths, beside the run's files and page.
#include <iostream>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/output.hpp"
#include "findpath/media/frame_pipeline.hpp"
#include "findpath/platform/context.hpp"
#include "findpath/platform/memory.hpp"
#include "findpath/render/camera.hpp"
#include "findpath/render/renderer.hpp"
#include "findpath/render/scene_builder.hpp"
#include "pipeline.hpp"
#include "progress.hpp"
#include "render.hpp"
#include "verdict.hpp"

namespace findpath {

namespace {

Verdict interrupted() {
  Verdict v;
  v.line = "interrupted";
  v.code = kExitInterrupted;
  v.outcome = "interrupted";
  return v;
}

// Bytes the pictures take while a render runs: the 4x multisampled colour and depth buffers,
// the resolved image, its read-back copy, the frames queued for PNG and video, a PNG being
// encoded.
double imageBytes(int width, int height) {
  const double pixels = static_cast<double>(width) * height;
  return pixels * (4 * (4 + 4) + 4 + 3 + 3 * 2 * queuedFrames(width, height) + 3);
}

}  // namespace

Verdict renderRun(const RenderArgs& a, const Scenario* given, const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  const Scenario sc = given ? *given : loadScenarioWith(a.run);
  const std::string& file = a.run.scenario;
  const Model model = compileModel(sc, file);
  EngineOptions eo;
  eo.engine = a.engine == "bullet" ? EngineKind::Bullet : EngineKind::Rk4;
  eo.physicsStep = a.physicsStep;
  // The frames are drawn from kept samples: every step for a small run, else about one a frame.
  eo.keepEvery = static_cast<double>(model.objectCount()) * stepCount(model) <= 5e6
                     ? 1
                     : std::max(1, static_cast<int>(1.0 / (a.fps * model.step())));
  // Everything that can be refused is refused before any work: the run, the camera, the image
  // size, and the GL context and renderer themselves. A name the font cannot draw is not
  // refused: the pictures draw its field instead, and say so.
  checkRun(model, eo, file);
  try {
    SceneBuilder::requireCamera(a.camera, sc.views);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--camera", e.what());
  }
  if (a.width % 2 || a.height % 2) {
    throw UsageError(a.width % 2 ? "--width" : "--height",
                     "expected an even number of pixels (H.264 video in yuv420p needs it)");
  }
  const double available = availableMemory();
  const double need = imageBytes(a.width, a.height);
  if (available > 0.0 && need > kMemoryShare * available) {
    throw UsageError("--width " + std::to_string(a.width) + " --height " + std::to_string(a.height),
                     "the frames need about " + formatBytes(need) +
                         " while they are drawn and encoded, and findpath uses at most 80% of "
                         "the " +
                         formatBytes(available) +
                         " this machine has available; expected a "
                         "smaller image");
  }
  const auto context = makeHeadlessContext(a.gl);
  Renderer renderer([&](const char* name) { return context->proc(name); }, a.width, a.height);
  const std::filesystem::path dir = outputDir(a.run.out, sc.name);
  const TrajectoryFormat format = trajectoryFormat(a.trajectory, model, 1, dir);
  prepareRunFolder(dir, !a.run.noPlots);
  ThreadPool pool(a.run.threads);
  // Ctrl-C or SIGTERM: during the run, the step under way ends it; during the drawing, the frame
  // under way; what was made so far is kept whole.
  if (!stop) catchStopSignals();
  const std::atomic<bool>& stopping = stop ? *stop : stopFlag();
  eo.loop.stop = &stopping;
  RunProgress running("render: the run", model, a.run.quiet,
                      eo.engine == EngineKind::Bullet
                          ? "a larger --physics-step, --engine rk4, or max_speed and "
                            "max_acceleration limits in the scenario"
                          : "max_speed and max_acceleration limits in the scenario");
  eo.progress = &running;
  const RunResult run = runRecorded(model, eo, &pool, dir, format);
  if (run.interrupted) {
    writeRunFiles(dir, model, run, format, true);
    std::cerr << "findpath: render interrupted during the run, at t = " << formatNumber(run.end)
              << " s of " << formatNumber(model.duration())
              << " s; no frames were drawn; the run's files hold it up to then\n";
    return interrupted();
  }
  const bool bullet = eo.engine == EngineKind::Bullet;
  SceneStyle style;
  style.ghost = a.ghost;
  style.names = a.labels == "all"       ? Labels::All
                : a.labels == "objects" ? Labels::Objects
                : a.labels == "none"    ? Labels::None
                                        : Labels::Auto;
  style.engine = bullet ? "Bullet" : "RK4";
  SceneBuilder scene(model, run.trajectory, run.report,
                     bullet ? &run.validation->contacts : nullptr, sc.views, style);
  if (!a.run.quiet) noteReplacedNames("render", file, scene.namesReplaced());

  const std::filesystem::path frames = dir / "frames";
  if (!a.noFrames) {
    prepareOutputDir(frames);
    // Frames of an earlier, longer render would otherwise linger past the new last one.
    for (const auto& e : std::filesystem::directory_iterator(frames)) {
      if (e.path().extension() == ".png" && e.path().filename().string().rfind("frame_", 0) == 0) {
        std::filesystem::remove(e.path());
      }
    }
  }
  writeRunFiles(dir, model, run, format);

  const SceneMeshes meshes(renderer, model);
  scene.useMeshes(meshes);
  // With neither frames nor a video asked for, the poster is the one picture: no frame is drawn.
  const bool framesWanted = !a.noFrames || !a.noVideo;
  const int count =
      framesWanted ? std::max(1, static_cast<int>(std::lround(run.trajectory.time.back() * a.fps)))
                   : 0;
  const double aspect = static_cast<double>(a.width) / a.height;
  PipelineOptions po;
  po.framesDir = a.noFrames ? std::filesystem::path() : frames;
  po.video = a.noVideo ? std::filesystem::path() : dir / (sc.name + ".mp4");
  po.width = a.width;
  po.height = a.height;
  po.fps = a.fps;
  po.pngThreads = 1;
  Progress progress("render", count, "frames", a.run.quiet || !framesWanted);
  double drawSeconds = 0.0;
  int drawn = 0;
  {
    FramePipeline pipeline(po);
    for (int k = 0; k < count && !stopping; ++k, ++drawn) {
      const double t = k / a.fps;
      const auto t0 = std::chrono::steady_clock::now();
      renderer.draw(scene.frame(t, scene.camera(a.camera, t, aspect)));
      const Image& img = renderer.readBack();
      drawSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      pipeline.push(img, k);
      progress.update(k + 1);
    }
    pipeline.finish();
  }
  progress.finish();
  if (stopping) {
    writeRunFiles(dir, model, run, format, true);
    std::cerr << "findpath: render interrupted after " << drawn << " of " << count
              << " frames; the video and the frames hold those\n";
    return interrupted();
  }
  const CameraView posterCamera = scene.camera(a.camera == "orbit" ? "iso" : a.camera, 0.0, aspect);
  renderer.draw(scene.poster(posterCamera));
  const std::filesystem::path poster = dir / (sc.name + ".png");
  writePng(poster, renderer.readBack());
  const Verdict verdict = verdictOf(model, run);
  if (!a.run.noPlots) {
    PageMedia media;
    media.poster = poster;
    media.video = a.noVideo ? std::filesystem::path() : po.video;
    // The replay's cameras are render's own, and its "poster" preset the poster's matrix.
    media.cameras = replayCameras(scene, aspect);
    media.replayPoster = ReplayPoster{
        {"poster", posterCamera.eye, posterCamera.target, posterCamera.up, posterCamera.fovY},
        viewProjection(posterCamera, a.width, a.height),
        a.width,
        a.height,
        scene.crowd() ? scene.posterTime() : run.trajectory.time.back()};
    media.views = sc.views;
    writeRunPage(dir, model, run, verdict, media);
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.run.quiet && a.run.summary) {
    if (framesWanted) {
      std::cout << sc.name << ": " << count << " frames at " << a.width << "x" << a.height << ", "
                << formatNumber(a.fps) << " frames/s of simulated time, camera " << a.camera
                << ", engine " << a.engine << " (" << context->kind() << ", "
                << renderer.glRenderer() << ")\n"
                << "  drawing and read-back: " << formatNumber(count / drawSeconds, 3)
                << " frames/s; whole job " << formatNumber(total, 3) << " s\n";
    } else {
      std::cout << sc.name << ": the poster alone at " << a.width << "x" << a.height
                << " (no frames, no video), camera " << a.camera << ", engine " << a.engine
                << " (" << context->kind() << ", " << renderer.glRenderer() << "); whole job "
                << formatNumber(total, 3) << " s\n";
    }
    std::cout << "  " << verdict.line << "\n";
    std::cout << "  "
              << vehicleLine(model, run.report,
                             run.failure.empty() ? std::nullopt : std::optional(run.end))
              << "\n";
    std::cout << "wrote " << poster.string();
    if (!a.noVideo) std::cout << ", " << po.video.string();
    if (!a.noFrames) std::cout << ", " << frames.string() << "/frame_*.png";
    std::cout << "\n";
  }
  // The verdict validate (or simulate, under --engine rk4) would give this run.
  return verdict;
}

namespace {

int render(const RenderArgs& a) {
  return renderRun(a, nullptr, nullptr).code;
}

}  // namespace

Command addRender(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  RenderArgs& a = *args;
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a run off-screen (OSMesa, no display): PNG frames, an H.264 video and a poster of "
      "the whole paths");
  addRunOptions(cmd, a.run);
  exitCodes(cmd,
            "0 no contact and every object arrived; 1 a contact (Bullet's; an analytic overlap "
            "under --engine rk4), or the run failed; 3 no contact, but some object did not "
            "arrive; 2 bad input or usage; 130 interrupted (Ctrl-C, SIGTERM: the video and the "
            "frames hold what was drawn).");
  cmd->add_option("--engine", a.engine, "bullet (default: contacts drawn as they happen) or rk4")
      ->check(oneOf({"bullet", "rk4"}));
  cmd->add_option("--width", a.width, "Image width in pixels, even (default 1280)")
      ->check(wholeWithin(16, 8192));
  cmd->add_option("--height", a.height, "Image height in pixels, even (default 720)")
      ->check(wholeWithin(16, 8192));
  cmd->add_option("--fps", a.fps, "Frames per second of simulated time (default 30)")
      ->check(within(1.0, 240.0));
  cmd->add_option("--camera", a.camera,
                  "iso (default), top, front, side, orbit, or a view the scenario defines");
  cmd->add_option("--physics-step", a.physicsStep, "Bullet substep (see validate)")
      ->check(atLeast(0.0, true));
  cmd->add_option("--gl", a.gl, "osmesa (default) or egl (surfaceless)")
      ->check(oneOf({"osmesa", "egl"}));
  cmd->add_flag("--no-frames", a.noFrames, "Skip the PNG frames");
  cmd->add_flag("--no-video", a.noVideo, "Skip the video");
  cmd->add_flag("--ghost", a.ghost, "Draw each whole path faintly from the start");
  addTrajectoryOption(cmd, a.trajectory);
  cmd->add_option("--labels", a.labels,
                  "Names beside what is drawn: all (objects, targets, obstacles), objects, none, "
                  "or auto (default: all up to 40 things, the objects' up to 40 objects, else "
                  "none)")
      ->check(oneOf({"auto", "all", "objects", "none"}));
  return {cmd, [args] { return render(*args); }};
}

}  // namespace findpath
