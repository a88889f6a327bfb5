// Draws a SceneView into the current GL 3.3 core context, off-screen with 4x multisampling, and
// reads the image back. It never creates a context: give it the context's proc loader.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "findpath/core/image.hpp"
#include "findpath/render/scene_view.hpp"

namespace findpath {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Renderer : public MeshStore {
 public:
  using ProcLoader = std::function<void (*(const char*))()>;

  // fontFile: a TrueType font (DejaVu Sans by default). Throws RenderError.
  Renderer(const ProcLoader& proc, int width, int height, const std::string& fontFile = "");
  ~Renderer() override;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Meshes on the GPU for MeshItems to refer to (an empty mesh gives no handle).
  MeshHandle createMesh(const MeshData& mesh) override;
  void destroyMesh(MeshHandle handle) override;

  void draw(const SceneView& view);
  // The last drawn frame; valid until the next draw.
  const Image& readBack();
  // What the context's own framebuffer (a window) shows now, e.g. with a GUI drawn over the
  // frame; valid until the next draw or read.
  const Image& readWindow(int framebufferWidth, int framebufferHeight);
  // Copies the last drawn frame to the context's own framebuffer (a window) of this size, into
  // its left `sceneWidth` pixels (all of it if 0), the rest cleared to the background.
  void present(int framebufferWidth, int framebufferHeight, int sceneWidth = 0);

  int width() const;
  int height() const;
  // GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string glRenderer() const;

 private:
  const Image& read(int width, int height);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The font findpath uses when none is given.
std::string defaultFontFile();

// The letters of UTF-8 `text` that the font has no glyph for, as UTF-8 (empty: it has them
// all). They would be drawn as a replacement mark: a command refuses such names up front.
std::string lettersMissing(const std::string& text, const std::string& fontFile = "");
// The same for each of `texts`, the font opened once.
std::vector<std::string> lettersMissingEach(const std::vector<std::string>& texts,
                                            const std::string& fontFile = "");

}  // namespace findpath
