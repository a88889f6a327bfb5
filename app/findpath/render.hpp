// findpath render's work, for the CLI and the Python module: a run drawn off-screen into PNG
// frames, an H.264 video and a poster, beside the run's files and page.
#pragma once

#include <atomic>
#include <string>

#include "cli.hpp"
#include "findpath/core/scenario.hpp"
#include "verdict.hpp"

namespace findpath {

struct RenderArgs {
  RunOptions run;
  std::string engine = "bullet", camera = "iso", gl = "osmesa", labels = "auto";
  std::string trajectory = "auto";
  int width = 1280, height = 720;
  double fps = 30.0, physicsStep = 0.0;
  bool noFrames = false, noVideo = false, ghost = false;
};

// Runs and draws `scenario` (null: a.run.scenario's file with the overrides), writing into
// a.run.out (default renders/<name>/). `stop` (null: SIGINT and SIGTERM, caught from here on)
// ends the run after the step under way, or the drawing after the frame under way; what was
// made is kept whole and the verdict's code is kExitInterrupted ("interrupted").
Verdict renderRun(const RenderArgs& a, const Scenario* scenario, const std::atomic<bool>* stop);

}  // namespace findpath
