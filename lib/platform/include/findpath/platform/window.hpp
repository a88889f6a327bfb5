// A desktop window with an OpenGL 3.3 core context (GLFW), for the live viewer.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "findpath/platform/context.hpp"

struct GLFWwindow;

namespace findpath {

class Window : public GlContext {
 public:
  // Throws ContextError when there is no display (or no GL 3.3 there).
  Window(int width, int height, const std::string& title);
  ~Window() override;

  GlProc proc(const char* name) const override;
  std::string kind() const override { return "GLFW window"; }

  bool shouldClose() const;
  void requestClose();
  void swapBuffers();
  void pollEvents();
  // The drawable size in pixels (differs from the window size on HiDPI screens).
  void framebufferSize(int& width, int& height) const;
  double seconds() const;  // since GLFW started
  GLFWwindow* native() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace findpath
