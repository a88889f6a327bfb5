#include "findpath/platform/window.hpp"

#include <GLFW/glfw3.h>

#include <cstdlib>

#include "findpath/platform/driver_allocations.hpp"

namespace findpath {

Window::Window(int width, int height, const std::string& title) {
  const DriverAllocations driver;
  if (std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr) {
    throw ContextError("no display (DISPLAY is not set)");
  }
  if (!glfwInit()) throw ContextError("GLFW cannot start (no display?)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    glfwTerminate();
    throw ContextError("cannot open a window with OpenGL 3.3 core on this display");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  pinDrivers();
}

Window::~Window() {
  const DriverAllocations driver;
  glfwDestroyWindow(window_);
  glfwTerminate();
}

GlProc Window::proc(const char* name) const {
  return glfwGetProcAddress(name);
}
bool Window::shouldClose() const {
  return glfwWindowShouldClose(window_);
}
void Window::requestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}
void Window::swapBuffers() {
  const DriverAllocations driver;
  glfwSwapBuffers(window_);
}
void Window::pollEvents() {
  glfwPollEvents();
}
void Window::framebufferSize(int& width, int& height) const {
  glfwGetFramebufferSize(window_, &width, &height);
}
double Window::seconds() const {
  return glfwGetTime();
}

}  // namespace findpath
