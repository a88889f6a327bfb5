// findpath view: the desktop demo.
#pragma once

#include <string>

namespace findpath {

struct ViewOptions {
  std::string scenario, controller, avoidance, camera = "iso";
  int width = 1280, height = 720;
  int frames = 0;          // > 0: run this many frames (each 1/60 s of wall time), then exit
  std::string screenshot;  // PNG of the last frame
  std::string keys;        // KEY@FRAME,... pressed at those frames
  std::string report;      // JSON of the end state (for tests)
  bool quiet = false;
};

// Opens the window and runs until Esc (or --frames). Returns the exit code; throws ScenarioError
// for a bad scenario before any window opens.
int runViewer(const ViewOptions& options);

}  // namespace findpath
