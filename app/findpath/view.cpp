// findpath view: the live Bullet world in a window, drawn by the same renderer as render.
#include "view.hpp"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <sys/stat.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "findpath/core/controller.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/png.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/platform/window.hpp"
#include "findpath/render/renderer.hpp"
#include "findpath/render/scene_builder.hpp"

namespace findpath {

namespace {

constexpr double kFrameSeconds = 1.0 / 60.0;  // a scripted frame's wall time
constexpr int kHistory = 2000;                // points in the panel's live plots

std::string fmt(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

long long mtimeOf(const std::string& file) {
  struct stat st {};
  return stat(file.c_str(), &st) == 0
             ? static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec
             : -1;
}

// One run of the scenario in Bullet, restarted whenever a parameter changes.
struct Live {
  Scenario scenario;
  std::unique_ptr<Model> model;
  Trajectory reference;  // RK4, for the bounds the cameras frame and the substep
  std::unique_ptr<BulletSession> session;
  std::unique_ptr<SceneBuilder> scene;
  Report referenceReport;
  Trajectory trail;
  std::vector<float> liapunov, clearance;
  double closest = std::numeric_limits<double>::infinity();
};

class Viewer {
 public:
  Viewer(const ViewOptions& o) : opt_(o), window_(o.width, o.height, "findpath: " + o.scenario) {}

  int run();
  void key(int key);
  void zoom(double steps) { distance_ *= std::pow(0.9, steps); }

 private:
  void load();
  void restart();
  void stepTo(double t);
  void sample();
  void panel();
  CameraView camera() const;
  void setView(const std::string& name);

  ViewOptions opt_;
  Window window_;
  std::unique_ptr<Renderer> renderer_;
  Scenario fileScenario_;
  Live live_;
  std::string error_;
  long long mtime_ = -1;
  bool paused_ = false, help_ = false, trails_ = true, labels_ = true;
  double speed_ = 1.0;
  double achieved_ = 1.0;  // simulated seconds per wall second, smoothed
  int restarts_ = 0, viewIndex_ = 0, shots_ = 0;
  // Orbit camera: around target at distance, yaw about z and pitch above the ground plane.
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double yaw_ = 0, pitch_ = 0.5, distance_ = 100, fov_ = 35;
  double lastX_ = 0, lastY_ = 0;
  bool dragging_ = false;
};

Viewer* viewerOf(GLFWwindow* w) {
  return static_cast<Viewer*>(glfwGetWindowUserPointer(w));
}

void keyCallback(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_RELEASE && !ImGui::GetIO().WantCaptureKeyboard) viewerOf(w)->key(key);
}

void scrollCallback(GLFWwindow* w, double, double dy) {
  if (!ImGui::GetIO().WantCaptureMouse) viewerOf(w)->zoom(dy);
}

void Viewer::load() {
  try {
    Scenario sc = loadScenario(opt_.scenario);
    if (!opt_.controller.empty())
      sc.controller = opt_.controller == "paper" ? ControllerKind::Paper : ControllerKind::Gradient;
    if (!opt_.avoidance.empty())
      sc.avoidance = opt_.avoidance == "solid" ? AvoidanceKind::Solid : AvoidanceKind::Point;
    fileScenario_ = sc;
    live_.scenario = sc;
    restart();
    setView(opt_.camera);
  } catch (const ScenarioError& e) {
    error_ = e.what();
  }
}

void Viewer::restart() {
  Live next;
  next.scenario = live_.scenario;
  try {
    next.model = std::make_unique<Model>(next.scenario);
    // The RK4 reference frames the cameras and sizes the substep. Its cost grows as n^2: for a
    // large scene only its start is run (about two seconds' worth of pair terms at most).
    Scenario head = next.scenario;
    const double terms = Controller(*next.model).pairTermsPerCall() * 4.0 * stepCount(*next.model);
    if (terms > 4e9) head.duration = std::max(head.step, head.duration * 4e9 / terms);
    next.reference = runRk4(Model(head), {1, 0});

    BulletOptions bo;
    bo.reference = &next.reference;
    bo.clearanceQueries = false;
    next.session = std::make_unique<BulletSession>(next.scenario, bo);
  } catch (const ScenarioError& e) {
    error_ = e.what();
    return;
  }
  error_.clear();
  SceneStyle style;
  style.engine = "Bullet";
  style.trails = trails_;
  style.labels = labels_;
  next.scene = std::make_unique<SceneBuilder>(*next.model, next.reference, next.referenceReport,
                                              nullptr, next.scenario.views, style);
  live_ = std::move(next);
  live_.trail.reserve(stepCount(*live_.model) + 2, live_.model->objectCount());
  sample();
  ++restarts_;
}

void Viewer::sample() {
  Points x, v, u;
  live_.session->state(x, v);
  live_.session->controller().accelerations(x, v, u);
  live_.trail.append(live_.session->time(), x, v, u);
  const Model& m = *live_.model;
  // The smallest surface-to-surface clearance now; large scenes are checked every 10th sample.
  if (m.objectCount() <= 200 || live_.trail.samples() % 10 == 1) {
    double c = std::numeric_limits<double>::infinity();
    for (int i = 0; i < m.objectCount(); ++i) {
      for (int j = i + 1; j < m.objectCount(); ++j) {
        c = std::min(c, (x.row(i) - x.row(j)).norm() - m.objectRadius()(i) - m.objectRadius()(j));
      }
      for (int k = 0; k < m.fixedCount(); ++k) {
        if (k != i)
          c = std::min(c, (x.row(i) - m.fixedCenter().row(k)).norm() - m.fixedRadius()(k) -
                              m.objectRadius()(i));
      }
    }
    live_.closest = std::min(live_.closest, c);
    live_.clearance.push_back(static_cast<float>(c));
  }
  live_.liapunov.push_back(
      static_cast<float>(std::log10(std::max(1e-12, live_.session->controller().liapunov(v)))));
  for (auto* h : {&live_.liapunov, &live_.clearance}) {
    if (h->size() > kHistory) h->erase(h->begin(), h->begin() + (h->size() - kHistory));
  }
}

void Viewer::stepTo(double t) {
  if (!live_.session) return;
  t = std::min(t, live_.model->duration());
  if (t <= live_.session->time()) return;
  live_.session->advanceTo(t);
  sample();
}

CameraView Viewer::camera() const {
  CameraView c;
  c.target = target_;
  c.fovY = fov_;
  c.eye =
      target_ + distance_ * Eigen::Vector3d(std::cos(pitch_) * std::cos(yaw_),
                                            std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_));
  return c;
}

void Viewer::setView(const std::string& name) {
  if (!live_.scene) return;
  CameraView c;
  try {
    int w, h;
    window_.framebufferSize(w, h);
    c = live_.scene->camera(name, live_.session ? live_.session->time() : 0.0,
                            static_cast<double>(std::max(w, 1)) / std::max(h, 1));
  } catch (const std::invalid_argument& e) {
    error_ = e.what();
    return;
  }
  const Eigen::Vector3d d = c.eye - c.target;
  target_ = c.target;
  distance_ = d.norm();
  // A top view looks straight down; keep a little tilt so the orbit stays defined.
  pitch_ = std::asin(std::clamp(d.z() / distance_, -0.999, 0.999));
  yaw_ = std::atan2(d.y(), d.x());
  fov_ = c.fovY;
}

void Viewer::key(int key) {
  switch (key) {
    case GLFW_KEY_SPACE:
      paused_ = !paused_;
      break;
    case GLFW_KEY_RIGHT:
      if (live_.session) stepTo(live_.session->time() + live_.model->step());
      break;
    case GLFW_KEY_R:
      restart();
      break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      speed_ = std::min(16.0, speed_ * 2);
      break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      speed_ = std::max(1.0 / 16, speed_ / 2);
      break;
    case GLFW_KEY_T:
      trails_ = !trails_;
      if (live_.scene) live_.scene->style().trails = trails_;
      break;
    case GLFW_KEY_L:
      labels_ = !labels_;
      if (live_.scene) live_.scene->style().labels = labels_;
      break;
    case GLFW_KEY_C:
      live_.scenario.controller = live_.scenario.controller == ControllerKind::Gradient
                                      ? ControllerKind::Paper
                                      : ControllerKind::Gradient;
      restart();
      break;
    case GLFW_KEY_A:
      live_.scenario.avoidance = live_.scenario.avoidance == AvoidanceKind::Point
                                     ? AvoidanceKind::Solid
                                     : AvoidanceKind::Point;
      restart();
      break;
    case GLFW_KEY_V:
      if (live_.scene) {
        const auto names = live_.scene->cameraNames();
        viewIndex_ = (viewIndex_ + 1) % static_cast<int>(names.size());
        setView(names[viewIndex_]);
      }
      break;
    case GLFW_KEY_P: {
      const std::string file = "findpath-screenshot-" + std::to_string(++shots_) + ".png";
      if (renderer_) {
        int w, h;
        window_.framebufferSize(w, h);
        writePng(file, renderer_->readWindow(w, h));
      }
      break;
    }
    case GLFW_KEY_F1:
      help_ = !help_;
      break;
    case GLFW_KEY_ESCAPE:
      window_.requestClose();
      break;
    default:
      break;
  }
}

void Viewer::panel() {
  int w, h;
  window_.framebufferSize(w, h);
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(w) - 330, 10), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(320, static_cast<float>(h) - 20), ImGuiCond_Always);
  ImGui::Begin("findpath", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.85f, 0.1f, 0.1f, 1));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
    ImGui::Separator();
  }
  Scenario& sc = live_.scenario;
  bool changed = false;
  ImGui::Text("Parameters (a change restarts the run)");
  changed |= ImGui::InputDouble("alpha", &sc.alpha, 0.5, 2.0, "%.3g");
  changed |= ImGui::InputDouble("beta", &sc.beta, 0.5, 2.0, "%.3g");
  for (ObjectSpec& o : sc.objects) {
    if (&o - sc.objects.data() >= 12) {
      ImGui::Text("(%zu more objects)", sc.objects.size() - 12);
      break;
    }
    double c = o.convergence(0);
    if (ImGui::InputDouble(("convergence " + o.name).c_str(), &c, 0.5, 2.0, "%.3g") && c > 0) {
      o.convergence = Eigen::Vector3d::Constant(c);
      changed = true;
    }
  }
  sc.alpha = std::max(0.0, sc.alpha);
  sc.beta = std::max(0.0, sc.beta);
  if (changed) restart();
  ImGui::Separator();
  if (live_.session) {
    ImGui::Text("t = %.2f s, speed %gx%s", live_.session->time(), speed_,
                paused_ ? ", paused" : "");
    ImGui::Text("%s controller, %s avoidance", toString(sc.controller), toString(sc.avoidance));
    ImGui::Text("log10 L(t)");
    ImGui::PlotLines("##L", live_.liapunov.data(), static_cast<int>(live_.liapunov.size()), 0,
                     nullptr, FLT_MAX, FLT_MAX, ImVec2(300, 80));
    ImGui::Text("smallest clearance (surface to surface)");
    ImGui::PlotLines("##c", live_.clearance.data(), static_cast<int>(live_.clearance.size()), 0,
                     nullptr, FLT_MAX, FLT_MAX, ImVec2(300, 80));
    const auto contacts = live_.session->contacts();
    ImGui::Text("Bullet contacts: %zu", contacts.size());
    for (const ContactEvent& c : contacts) {
      ImGui::BulletText("%s-%s  %.2f-%.2f s, %.2g deep", c.a.c_str(), c.b.c_str(), c.tStart, c.tEnd,
                        c.maxDepth);
    }
  }
  ImGui::End();
}

int Viewer::run() {
  glfwSetWindowUserPointer(window_.native(), this);
  glfwSetKeyCallback(window_.native(), keyCallback);
  glfwSetScrollCallback(window_.native(), scrollCallback);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForOpenGL(window_.native(), true);
  ImGui_ImplOpenGL3_Init("#version 330");
  mtime_ = mtimeOf(opt_.scenario);
  load();

  // --keys: KEY@FRAME, so that tests drive the viewer through the same handler as a person.
  std::vector<std::pair<int, int>> script;
  std::stringstream keys(opt_.keys);
  std::string item;
  const std::map<std::string, int> names = {
      {"space", GLFW_KEY_SPACE}, {"right", GLFW_KEY_RIGHT}, {"R", GLFW_KEY_R},
      {"+", GLFW_KEY_EQUAL},     {"-", GLFW_KEY_MINUS},     {"T", GLFW_KEY_T},
      {"L", GLFW_KEY_L},         {"C", GLFW_KEY_C},         {"A", GLFW_KEY_A},
      {"V", GLFW_KEY_V},         {"P", GLFW_KEY_P},         {"F1", GLFW_KEY_F1},
      {"Esc", GLFW_KEY_ESCAPE}};
  while (std::getline(keys, item, ',')) {
    const size_t at = item.find('@');
    auto it = names.find(item.substr(0, at));
    if (at == std::string::npos || it == names.end()) {
      throw ScenarioError(
          "", "--keys",
          "expected KEY@FRAME with KEY one of space right R + - T L C A V P F1 Esc, got \"" + item +
              "\"");
    }
    script.emplace_back(std::stoi(item.substr(at + 1)), it->second);
  }

  const bool scripted = opt_.frames > 0;
  int frame = 0, rw = 0, rh = 0;
  double last = window_.seconds();
  const double start = last;  // frames per second count from here, after the first load
  double drawSeconds = 0.0;   // of which drawing the scene and the panel
  while (!window_.shouldClose() && (!scripted || frame < opt_.frames)) {
    window_.pollEvents();
    for (const auto& [at, k] : script) {
      if (at == frame) key(k);
    }
    if (frame % 10 == 0) {
      const long long m = mtimeOf(opt_.scenario);
      if (m != mtime_) mtime_ = m, load();
    }
    const double now = window_.seconds();
    const double dt = scripted ? kFrameSeconds : std::min(0.1, now - last);
    last = now;
    const double before = live_.session ? live_.session->time() : 0.0;
    if (!paused_ && live_.session) {
      const double goal = live_.session->time() + dt * speed_;
      if (scripted) {
        stepTo(goal);
      } else {
        // At most 25 ms of physics per frame, so the window stays responsive; a scene too big
        // for real time then runs slower, and the overlay says how much.
        const double budgetEnd = window_.seconds() + 0.025;
        const double chunk = 10 * live_.session->bound().physicsStep;
        while (live_.session->time() < std::min(goal, live_.model->duration()) - 1e-12 &&
               window_.seconds() < budgetEnd) {
          stepTo(std::min(goal, live_.session->time() + chunk));
        }
      }
      achieved_ = 0.9 * achieved_ + 0.1 * (dt > 0 ? (live_.session->time() - before) / dt : 0.0);
    }

    // Mouse: left drag orbits, right or middle drag pans, the wheel zooms.
    double mx, my;
    glfwGetCursorPos(window_.native(), &mx, &my);
    const bool left = glfwGetMouseButton(window_.native(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool pan = glfwGetMouseButton(window_.native(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
                     glfwGetMouseButton(window_.native(), GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    if ((left || pan) && dragging_ && !ImGui::GetIO().WantCaptureMouse) {
      const double dx = mx - lastX_, dy = my - lastY_;
      if (left) {
        yaw_ -= 0.008 * dx;
        pitch_ = std::clamp(pitch_ + 0.008 * dy, -1.5, 1.5);
      } else {
        const CameraView c = camera();
        const Eigen::Vector3d fwd = (c.target - c.eye).normalized();
        const Eigen::Vector3d right = fwd.cross(c.up).normalized(), up = right.cross(fwd);
        target_ += distance_ * 0.0015 * (-dx * right + dy * up);
      }
    }
    dragging_ = left || pan;
    lastX_ = mx, lastY_ = my;

    int fw, fh;
    window_.framebufferSize(fw, fh);
    fw = std::max(fw, 16), fh = std::max(fh, 16);
    if (!renderer_ || fw != rw || fh != rh) {
      renderer_ =
          std::make_unique<Renderer>([this](const char* n) { return window_.proc(n); }, fw, fh);
      rw = fw, rh = fh;
    }
    SceneView view;
    if (live_.scene) {
      view =
          live_.scene->liveFrame(live_.trail, live_.session->contacts(), live_.closest, camera());
      view.overlay.push_back(
          "speed " + fmt(speed_) + "x" + (paused_ ? ", PAUSED" : "") +
          (!paused_ && achieved_ < 0.9 * speed_
               ? " (running at " + fmt(achieved_, 2) + "x: the scene is too big for real time)"
               : "") +
          "   F1: help");
      if (help_) {
        for (const char* line :
             {"drag: orbit   right/middle drag: pan   wheel: zoom",
              "space: pause   right arrow: one step   R: restart   +/-: speed",
              "T: trails   L: labels   C: controller   A: avoidance   V: next view",
              "P: screenshot   Esc: quit"}) {
          view.overlay.push_back(line);
        }
      }
    } else {
      view.overlay = {"the scenario cannot run: see the panel"};
    }
    const double drawStart = window_.seconds();
    renderer_->draw(view);
    renderer_->present(fw, fh);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    panel();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    drawSeconds += window_.seconds() - drawStart;
    ++frame;
    // The window as it shows, panel included: the last frame, before it is swapped away.
    if (frame == opt_.frames && !opt_.screenshot.empty())
      writePng(opt_.screenshot, renderer_->readWindow(fw, fh));
    window_.swapBuffers();
  }
  const double elapsed = window_.seconds() - start;
  if (!opt_.report.empty()) {
    nlohmann::json doc = {{"frames", frame},
                          {"seconds", elapsed},
                          {"fps", frame / std::max(elapsed, 1e-9)},
                          {"draw_fps", frame / std::max(drawSeconds, 1e-9)},
                          {"paused", paused_},
                          {"restarts", restarts_ - 1},
                          {"speed", speed_},
                          {"sim_time", live_.session ? live_.session->time() : 0.0},
                          {"error", error_},
                          {"width", rw},
                          {"height", rh}};
    if (live_.session) {
      const CameraView c = camera();
      Points x, v;
      live_.session->state(x, v);
      for (int i = 0; i < live_.model->objectCount(); ++i) {
        double px = 0, py = 0;
        const bool seen = Renderer::project(c, rw, rh, x.row(i).transpose(), px, py);
        doc["objects"].push_back(
            {{"name", live_.model->objectName(i)}, {"pixel", {px, py}}, {"visible", seen}});
      }
      doc["contacts"] = live_.session->contacts().size();
    }
    writeFileAtomic(opt_.report, doc.dump(2) + "\n");
  }
  if (!opt_.quiet) {
    std::cout << "view: " << frame << " frames in " << fmt(elapsed) << " s, "
              << fmt(frame / std::max(elapsed, 1e-9)) << " frames/s at " << rw << "x" << rh
              << " (drawing alone: " << fmt(frame / std::max(drawSeconds, 1e-9)) << " frames/s)\n";
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return 0;
}

}  // namespace

int runViewer(const ViewOptions& options) {
  // The scenario must load before a window opens: a bad file is an error, not an empty window.
  loadScenario(options.scenario);
  std::unique_ptr<Viewer> viewer;
  try {
    viewer = std::make_unique<Viewer>(options);
  } catch (const ContextError& e) {
    std::cerr << "findpath view: " << e.what()
              << ". The viewer needs a desktop; for headless output use: findpath render "
              << options.scenario << "\n";
    return 1;
  }
  return viewer->run();
}

}  // namespace findpath
