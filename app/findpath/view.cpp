// findpath view: the live Bullet world in a window, drawn by the same renderer as render.

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/data.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/png.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/platform/window.hpp"
#include "findpath/render/camera.hpp"
#include "findpath/render/renderer.hpp"
#include "findpath/render/scene_builder.hpp"
#include "pipeline.hpp"

namespace findpath {

namespace {

struct ViewOptions {
  std::string scenario, controller, avoidance, camera = "iso";
  int width = 1280, height = 720;
  int frames = 0;          // > 0: run this many frames (each 1/60 s of wall time), then exit
  std::string screenshot;  // PNG of the last frame
  std::string keys;        // KEY@FRAME,... pressed at those frames
  std::vector<std::pair<int, int>> script;  // the keys parsed: (frame, GLFW key)
  std::string clicks;                       // X:Y@FRAME,... left clicks at those pixels
  struct Click {
    int frame;
    double x, y;  // framebuffer pixels, x right, y down (as --report gives the objects')
  };
  std::vector<Click> clickScript;  // the clicks parsed
  std::string report;              // JSON of the end state (for tests)
  bool quiet = false;
};

constexpr double kFrameSeconds = 1.0 / 60.0;  // a scripted frame's wall time
// A frame the window may take (20 frames/s): physics gets what drawing leaves of it, between
// kLeastPhysics and kMostPhysics, so that a crowd too big for real time runs slower (the
// overlay says how much) while the camera still turns smoothly.
constexpr double kFrameBudget = 0.05, kLeastPhysics = 0.002, kMostPhysics = 0.025;
constexpr int kMostSubsteps = 1 << 16;  // in one chunk, for scenes whose substeps cost nothing
constexpr int kPanelWidth = 340;        // the side panel and its margins, pixels
// A click picks the object under it, or failing that the nearest within this many pixels of its
// outline (a crowd's spheres are a few pixels across); a press that moves farther is a drag.
constexpr double kPickSlack = 6.0, kDragPixels = 5.0;

// The part of a window of this width the scene is drawn in: beside the panel, where there is
// room for both.
int sceneWidth(int window) {
  return window > 2 * kPanelWidth ? window - kPanelWidth : window;
}
constexpr int kHistory = 2000;  // points in the panel's live plots

std::string fmt(double v, int digits = 3) {
  return formatNumber(v, digits);
}

long long mtimeOf(const std::string& file) {
  struct stat st {};
  return stat(file.c_str(), &st) == 0
             ? static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec
             : -1;
}

// One run of the scenario in Bullet, restarted whenever a parameter changes. Held by pointer and
// never moved: the session and the scene builder refer to its members.
struct Live {
  explicit Live(const Scenario& sc, const std::string& file)
      : scenario(sc), model(compileModel(sc, file)) {}
  Scenario scenario;
  Model model;           // compiled once per restart; the session and the scene read it
  Trajectory reference;  // RK4, for the bounds the cameras frame and the substep
  std::unique_ptr<BulletSession> session;
  Report referenceReport;
  std::unique_ptr<SceneBuilder> scene;
  Trajectory trail;
  std::unique_ptr<RunMonitor> monitor;         // the live run's metrics, sample by sample
  std::vector<float> liapunov, clearance, at;  // the panel's histories, and their times
  double closest = std::numeric_limits<double>::infinity();
  std::string failure;  // why the run stopped (it is then not stepped again until a restart)
};

// A run of the scenario, ready to step: compiled once, a head of its RK4 run (which frames the
// cameras and sizes the substep), its Bullet session and its scene. Throws ScenarioError or
// MemoryError (naming `file`) if the scenario cannot run.
std::unique_ptr<Live> makeLive(const Scenario& scenario, const std::string& file, ThreadPool& pool,
                               const SceneStyle& style) {
  auto live = std::make_unique<Live>(scenario, file);
  // The RK4 reference's cost grows with the pair terms of a call (n^2 for the global L): for a
  // large scene only its start is run, a budget of pair terms (a fraction of a second at a few
  // hundred million a second; a 10,000-object swap's whole reference took minutes).
  constexpr double kReferenceTerms = 4e8;
  Data start(live->model, &pool);
  start.evaluateState();
  const double terms = static_cast<double>(start.now.pairTerms) * 4.0 * stepCount(live->model);
  const double until =
      terms > kReferenceTerms
          ? std::max(live->model.step(), live->model.duration() * kReferenceTerms / terms)
          : 0.0;
  live->reference = runRk4(live->model, {1, &pool, until});
  BulletOptions bo;
  bo.clearanceQueries = false;
  bo.pool = &pool;
  live->session = std::make_unique<BulletSession>(live->model, bo);
  live->scene = std::make_unique<SceneBuilder>(live->model, live->reference, live->referenceReport,
                                               nullptr, live->scenario.views, style);
  live->trail.reserve(stepCount(live->model) + 2, live->model.objectCount());
  live->monitor = std::make_unique<RunMonitor>(live->model, stepCount(live->model), &pool);
  return live;
}

SceneStyle liveStyle(bool trails, bool labels) {
  SceneStyle style;
  style.engine = "Bullet";
  style.trails = trails;
  style.labels = labels;
  return style;
}

class Viewer {
 public:
  // `first`: the run to show first, made before any window opened, from the file as it was at
  // `mtime` (taken before it was read, so that a change while the window opens is seen).
  Viewer(const ViewOptions& o, std::unique_ptr<ThreadPool> pool, Scenario params,
         std::unique_ptr<Live> first, long long mtime)
      : opt_(o),
        window_(o.width, o.height, "findpath: " + o.scenario),
        pool_(std::move(pool)),
        params_(std::move(params)),
        live_(std::move(first)),
        mtime_(mtime) {}

  int run();
  void key(int key);
  void zoom(double steps) { distance_ *= std::pow(0.9, steps); }
  // The left button pressed or let go at (x, y), framebuffer pixels: a click (no drag
  // between) picks what is under it.
  void mouse(bool down, double x, double y);
  // A scripted click: on the scene as mouse() takes it; on the panel given to Dear ImGui as its
  // mouse over three frames (move, press, release), as a person's click reaches it.
  void click(int frame, double x, double y);

 private:
  void load();
  void restart(const Scenario& scenario);
  // To time t (at most the scenario's end); then samples the state for the trail, the panel's
  // histories and the monitor, unless `sampled` is false (the caller samples later).
  void stepTo(double t, bool sampled = true);
  void sample();
  void panel();
  // An InputDouble, its frame's pixels kept for --report.
  bool input(const std::string& label, double* value);
  void pickedPanel(bool& changed);
  // The object whose sphere is under pixel (x, y) of the scene, the nearest to the eye; else
  // the one whose outline is nearest, within kPickSlack; else -1.
  int objectAt(double x, double y) const;
  CameraView camera() const;
  // The pixels of the scene beside the panel.
  void sceneSize(int& width, int& height) const;
  void setView(const std::string& name);

  void makeRenderer(int width, int height);

  ViewOptions opt_;
  Window window_;
  std::unique_ptr<ThreadPool> pool_;  // every run's controller threads
  std::unique_ptr<Renderer> renderer_;
  Scenario params_;  // the scenario as the panel and the keys have set it
  std::unique_ptr<Live> live_;
  std::unique_ptr<SceneMeshes> meshes_;  // the live scene's meshes in renderer_: goes first
  std::string error_;
  long long mtime_ = -1;
  bool paused_ = false, help_ = false, trails_ = true, labels_ = true;
  double speed_ = 1.0;
  double achieved_ = 1.0;     // simulated seconds per wall second, smoothed
  int chunkSubsteps_ = 10;    // physics substeps stepped between looks at the clock
  double credit_ = 0.0;       // seconds of physics the frames have left for it
  double substepCost_ = 0.0;  // wall seconds per substep in the last chunk
  int restarts_ = 0, viewIndex_ = 0, shots_ = 0;
  // Orbit camera: around target at distance, yaw about z and pitch above the ground plane.
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double yaw_ = 0, pitch_ = 0.5, distance_ = 100, fov_ = 35;
  double lastX_ = 0, lastY_ = 0;
  bool dragging_ = false;
  int picked_ = -1;       // the object a click picked, or -1
  bool pressed_ = false;  // the left button is down since (pressX_, pressY_)
  double pressX_ = 0, pressY_ = 0;
  // Dear ImGui's mouse at frames of a scripted click on the panel: position and button.
  std::map<int, std::pair<ImVec2, bool>> panelMouse_;
  std::vector<ViewerState::Control> controls_;  // the panel's, as last drawn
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

void mouseButtonCallback(GLFWwindow* w, int button, int action, int) {
  if (button != GLFW_MOUSE_BUTTON_LEFT || ImGui::GetIO().WantCaptureMouse) return;
  double x, y;
  glfwGetCursorPos(w, &x, &y);
  // Cursor positions are in screen coordinates; the scene's pixels are the framebuffer's.
  int ww, wh, fw, fh;
  glfwGetWindowSize(w, &ww, &wh);
  glfwGetFramebufferSize(w, &fw, &fh);
  viewerOf(w)->mouse(action == GLFW_PRESS, x * fw / std::max(ww, 1), y * fh / std::max(wh, 1));
}

void Viewer::load() {
  try {
    Scenario sc = loadScenario(opt_.scenario);
    applyOverrides(sc, opt_.controller, opt_.avoidance);
    params_ = sc;
    restart(params_);
    setView(opt_.camera);
  } catch (const ScenarioError& e) {
    error_ = e.what();
  } catch (const MemoryError& e) {
    error_ = e.what();
  }
}

void Viewer::restart(const Scenario& scenario) {
  std::unique_ptr<Live> next;
  try {
    next = makeLive(scenario, opt_.scenario, *pool_, liveStyle(trails_, labels_));
  } catch (const ScenarioError& e) {
    error_ = e.what();
    return;
  } catch (const MemoryError& e) {
    error_ = e.what();
    return;
  }
  error_.clear();
  // The old scene's meshes go before it does; the new one's come into the same renderer.
  meshes_.reset();
  live_ = std::move(next);
  if (renderer_) {
    meshes_ = std::make_unique<SceneMeshes>(*renderer_, live_->model);
    live_->scene->useMeshes(*meshes_);
  }
  sample();
  ++restarts_;
  // The new scene's physics costs what it costs: measured again from its first chunk.
  credit_ = substepCost_ = 0.0;
  chunkSubsteps_ = 10;
}

void Viewer::mouse(bool down, double x, double y) {
  if (down) {
    pressed_ = true, pressX_ = x, pressY_ = y;
    return;
  }
  if (pressed_ && std::hypot(x - pressX_, y - pressY_) < kDragPixels) picked_ = objectAt(x, y);
  pressed_ = false;
}

void Viewer::sceneSize(int& width, int& height) const {
  int fw, fh;
  window_.framebufferSize(fw, fh);
  width = sceneWidth(std::max(fw, 16));
  height = std::max(fh, 16);
}

void Viewer::click(int frame, double x, double y) {
  int w, h;
  sceneSize(w, h);
  if (x < w) {
    mouse(true, x, y);
    mouse(false, x, y);
    return;
  }
  const ImVec2 at(static_cast<float>(x), static_cast<float>(y));
  panelMouse_[frame] = {at, false};
  panelMouse_[frame + 1] = {at, true};
  panelMouse_[frame + 2] = {at, false};
}

int Viewer::objectAt(double px, double py) const {
  int w, h;
  sceneSize(w, h);
  if (!live_ || px < 0 || py < 0 || px >= w || py >= h) return -1;
  const CameraView c = camera();
  const Eigen::Matrix4d vp = viewProjection(c, w, h);
  const Points& x = live_->session->data().x;
  int hit = -1, near = -1;
  double hitDepth = std::numeric_limits<double>::infinity(), nearGap = kPickSlack;
  for (int i = 0; i < live_->model.objectCount(); ++i) {
    const Eigen::Vector3d p = x.row(i).transpose();
    double sx, sy;
    if (!project(vp, w, h, p, sx, sy)) continue;
    const double depth = (p - c.eye).norm();
    const double r = live_->model.objectRadius()(i) * pixelsPerUnit(c, h, depth);
    const double gap = std::hypot(sx - px, sy - py) - r;
    if (gap <= 0 && depth < hitDepth) hit = i, hitDepth = depth;
    if (gap > 0 && gap < nearGap) near = i, nearGap = gap;
  }
  return hit >= 0 ? hit : near;
}

void Viewer::makeRenderer(int width, int height) {
  meshes_.reset();
  renderer_ =
      std::make_unique<Renderer>([this](const char* n) { return window_.proc(n); }, width, height);
  if (live_) {
    meshes_ = std::make_unique<SceneMeshes>(*renderer_, live_->model);
    live_->scene->useMeshes(*meshes_);
  }
}

void Viewer::sample() {
  // The state the session reached, evaluated there once (the next substep steers with it).
  const Data& d = live_->session->data();
  live_->trail.append(d.t, d.x, d.v, d.u);
  const double l = d.now.liapunov;
  live_->monitor->observe(d);
  const double c = live_->monitor->lastClearance();
  live_->closest = std::min(live_->closest, c);
  live_->clearance.push_back(static_cast<float>(c));
  live_->at.push_back(static_cast<float>(live_->session->time()));
  live_->liapunov.push_back(static_cast<float>(std::log10(std::max(1e-12, l))));
  for (auto* h : {&live_->liapunov, &live_->clearance, &live_->at}) {
    if (h->size() > kHistory) h->erase(h->begin(), h->begin() + (h->size() - kHistory));
  }
}

void Viewer::stepTo(double t, bool sampled) {
  if (!live_) return;
  t = std::min(t, live_->model.duration());
  if (t <= live_->session->time() || !live_->failure.empty()) return;
  live_->failure = live_->session->advanceTo(t).what;
  if (!live_->failure.empty()) {
    std::cerr << "findpath: view: the run stopped at t = " << fmt(live_->session->time())
              << " s: " << live_->failure << "\n";
  }
  if (sampled) sample();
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
  if (!live_) return;
  CameraView c;
  try {
    int w, h;
    window_.framebufferSize(w, h);
    c = live_->scene->camera(name, live_ ? live_->session->time() : 0.0,
                             static_cast<double>(std::max(sceneWidth(w), 1)) / std::max(h, 1));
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
      if (live_) stepTo(live_->session->time() + live_->model.step());
      break;
    case GLFW_KEY_R:
      restart(params_);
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
      if (live_) live_->scene->style().trails = trails_;
      break;
    case GLFW_KEY_L:
      labels_ = !labels_;
      if (live_) live_->scene->style().labels = labels_;
      break;
    case GLFW_KEY_C:
      params_.controller = params_.controller == ControllerKind::Gradient
                               ? ControllerKind::Paper
                               : ControllerKind::Gradient;
      restart(params_);
      break;
    case GLFW_KEY_A:
      params_.avoidance =
          params_.avoidance == AvoidanceKind::Point ? AvoidanceKind::Solid : AvoidanceKind::Point;
      restart(params_);
      break;
    case GLFW_KEY_V:
      if (live_) {
        const auto names = live_->scene->cameraNames();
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

bool Viewer::input(const std::string& label, double* value) {
  const ImVec2 at = ImGui::GetCursorScreenPos();
  // Narrow enough that the label beside it is never cut at the panel's edge, and, for labels up
  // to the length of the longest the panel writes for a name of six letters, as wide as the
  // others.
  const float labelWidth = std::max(ImGui::CalcTextSize("convergence of A00000").x,
                                    ImGui::CalcTextSize(label.c_str()).x);
  const float width = std::max(
      60.0f, ImGui::GetContentRegionAvail().x - labelWidth - ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::SetNextItemWidth(width);
  const bool changed = ImGui::InputDouble(label.c_str(), value, 0.5, 2.0, "%.3g");
  controls_.push_back({label, at.x, at.y, at.x + width, at.y + ImGui::GetFrameHeight()});
  return changed;
}

// The picked object: what it is doing and its own parameters (its convergence may be set).
void Viewer::pickedPanel(bool& changed) {
  if (!live_ || picked_ < 0 || picked_ >= live_->model.objectCount()) {
    if (live_ && isCrowd(live_->model.objectCount()))
      ImGui::TextWrapped("Click an object to see it and its path.");
    return;
  }
  const int i = picked_;
  const Model& m = live_->model;
  const Data& d = live_->session->data();
  const double distance = (d.x.row(i) - m.targetCenter().row(i)).norm();
  ImGui::Separator();
  ImGui::Text("%s (click elsewhere to let go)", m.objectName(i).c_str());
  ImGui::Text("speed %s, %s from its target%s", fmt(d.v.row(i).norm()).c_str(),
              fmt(distance).c_str(), distance <= m.targetRadius()(i) ? " (inside)" : "");
  ImGui::Text("at (%s, %s, %s)", fmt(d.x(i, 0)).c_str(), fmt(d.x(i, 1)).c_str(),
              fmt(d.x(i, 2)).c_str());
  ImGui::Text("radius %s, mass %s, target %s of radius %s", fmt(m.objectRadius()(i)).c_str(),
              fmt(m.mass()(i)).c_str(), m.fixedName(i).c_str(), fmt(m.targetRadius()(i)).c_str());
  // The panel's parameters may be a reloaded file's that failed to start.
  if (i >= static_cast<int>(params_.objects.size())) return;
  ObjectSpec& o = params_.objects[i];
  double c = o.convergence(0);
  if (input("convergence of " + o.name, &c) && c > 0) {
    o.convergence = Eigen::Vector3d::Constant(c);
    changed = true;
  }
}

void Viewer::panel() {
  controls_.clear();
  int w, h;
  window_.framebufferSize(w, h);
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(w - kPanelWidth + 10), 10), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth - 20, static_cast<float>(h) - 20), ImGuiCond_Always);
  ImGui::Begin("findpath", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.85f, 0.1f, 0.1f, 1));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
    ImGui::Separator();
  }
  Scenario& sc = params_;
  bool changed = false;
  ImGui::Text("Parameters (a change restarts the run)");
  changed |= input("alpha", &sc.alpha);
  changed |= input("beta", &sc.beta);
  if (isCrowd(static_cast<int>(sc.objects.size()))) {
    // One control for the crowd; each object's own is the pick's.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const ObjectSpec& o : sc.objects)
      lo = std::min(lo, o.convergence(0)), hi = std::max(hi, o.convergence(0));
    double c = lo;
    if (input("convergence, all " + std::to_string(sc.objects.size()), &c) && c > 0) {
      for (ObjectSpec& o : sc.objects) o.convergence = Eigen::Vector3d::Constant(c);
      changed = true;
    }
    if (hi > lo)
      ImGui::TextWrapped("(they differ, up to %s: a change sets them all)", fmt(hi).c_str());
  } else {
    for (ObjectSpec& o : sc.objects) {
      if (&o - sc.objects.data() >= 12) {
        ImGui::Text("(%zu more objects)", sc.objects.size() - 12);
        break;
      }
      double c = o.convergence(0);
      if (input("convergence " + o.name, &c) && c > 0) {
        o.convergence = Eigen::Vector3d::Constant(c);
        changed = true;
      }
    }
  }
  pickedPanel(changed);
  sc.alpha = std::max(0.0, sc.alpha);
  sc.beta = std::max(0.0, sc.beta);
  if (changed) restart(params_);
  ImGui::Separator();
  if (live_) {
    ImGui::Text("t = %.2f s, speed %gx%s", live_->session->time(), speed_,
                paused_ ? ", paused" : "");
    ImGui::Text("%s controller, %s avoidance", toString(sc.controller), toString(sc.avoidance));
    // The mini-plots say their range and their time span: a line without values reads nothing.
    auto plot = [&](const char* id, const char* what, const std::vector<float>& y) {
      if (y.empty()) return;
      const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
      ImGui::Text("%s", what);
      const std::string top = "max " + fmt(*hi);
      ImGui::PlotLines(id, y.data(), static_cast<int>(y.size()), 0, top.c_str(), *lo, *hi,
                       ImVec2(kPanelWidth - 40, 80));
      ImGui::Text("min %s, now %s; t = %s to %s s", fmt(*lo).c_str(), fmt(y.back()).c_str(),
                  fmt(live_->at.front()).c_str(), fmt(live_->at.back()).c_str());
    };
    plot("##L", "log10 L(t)", live_->liapunov);
    plot("##c", "smallest clearance (surface to surface)", live_->clearance);
    const auto contacts = live_->session->contacts();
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
  glfwSetMouseButtonCallback(window_.native(), mouseButtonCallback);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForOpenGL(window_.native(), true);
  ImGui_ImplOpenGL3_Init("#version 330");
  sample();
  setView(opt_.camera);

  const std::vector<std::pair<int, int>>& script = opt_.script;

  const bool scripted = opt_.frames > 0;
  int frame = 0, rw = 0, rh = 0;
  double last = window_.seconds();
  const double start = last;  // frames per second count from here, after the first load
  double drawSeconds = 0.0;   // of which drawing the scene and the panel
  double drawing = 0.0;       // the last frame's wall time but its physics
  while (!window_.shouldClose() && (!scripted || frame < opt_.frames)) {
    window_.pollEvents();
    for (const auto& [at, k] : script) {
      if (at == frame) key(k);
    }
    for (const ViewOptions::Click& c : opt_.clickScript) {
      if (c.frame == frame) click(frame, c.x, c.y);
    }
    if (frame % 10 == 0) {
      const long long m = mtimeOf(opt_.scenario);
      if (m != mtime_) mtime_ = m, load();
    }
    const double now = window_.seconds();
    const double dt = scripted ? kFrameSeconds : std::min(0.1, now - last);
    last = now;
    const double before = live_ ? live_->session->time() : 0.0;
    if (!paused_ && live_) {
      const double goal = live_->session->time() + dt * speed_;
      if (scripted) {
        stepTo(goal);
      } else {
        // Physics gets what drawing leaves of a frame's budget, saved up where one substep
        // costs more than that (10,000 objects: a substep every few frames). It runs in chunks
        // of about a fifth of a frame's physics (one substep at least); the state is sampled
        // once a frame.
        credit_ = std::min(kMostPhysics, credit_ + std::clamp(kFrameBudget - drawing, kLeastPhysics,
                                                              kMostPhysics));
        const double end = std::min(goal, live_->model.duration()) - 1e-12;
        while (live_->session->time() < end && live_->failure.empty() &&
               credit_ >= std::min(chunkSubsteps_ * substepCost_, kMostPhysics)) {
          const double t0 = window_.seconds(), from = live_->session->time();
          const double substep = live_->session->bound().physicsStep;
          stepTo(std::min(goal, from + chunkSubsteps_ * substep), false);
          const double took = window_.seconds() - t0;
          // A debt of at most one frame's physics: an overrun never stops it for long.
          credit_ = std::max(credit_ - took, -kMostPhysics);
          // Per substep stepped (a chunk cut short by the goal steps fewer than asked).
          substepCost_ = took / std::max(1.0, (live_->session->time() - from) / substep);
          chunkSubsteps_ = static_cast<int>(std::clamp(
              0.2 * kMostPhysics / std::max(substepCost_, 1e-9), 1.0, double(kMostSubsteps)));
        }
        if (live_->session->time() >= end) credit_ = std::min(credit_, 0.0);  // caught up
        if (live_->session->time() > before) sample();
      }
      achieved_ = 0.9 * achieved_ + 0.1 * (dt > 0 ? (live_->session->time() - before) / dt : 0.0);
    }

    const double afterPhysics = window_.seconds();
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

    int fw, fh, sw, sh;
    window_.framebufferSize(fw, fh);
    fw = std::max(fw, 16), fh = std::max(fh, 16);
    sceneSize(sw, sh);
    if (!renderer_ || sw != rw || sh != rh) {
      makeRenderer(sw, sh);
      rw = sw, rh = sh;
    }
    SceneView view;
    if (live_) {
      if (picked_ >= live_->model.objectCount()) picked_ = -1;
      live_->scene->style().highlight =
          picked_ >= 0 ? std::vector<int>{picked_} : std::vector<int>{};
      view = live_->scene->liveFrame(live_->trail, live_->session->contacts(), live_->closest,
                                     camera());
      view.overlay.push_back(
          "speed " + fmt(speed_) + "x" + (paused_ ? ", PAUSED" : "") +
          (!paused_ && achieved_ < 0.9 * speed_
               ? " (running at " + fmt(achieved_, 2) + "x: the scene is too big for real time)"
               : "") +
          "   F1: help");
      if (!live_->failure.empty()) {
        view.overlay.push_back("RUN FAILED at t = " + fmt(live_->session->time()) +
                               " s: " + live_->failure + "   R: restart");
      }
      if (help_) {
        for (const char* line :
             {"drag: orbit   right/middle drag: pan   wheel: zoom   click: pick an object",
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
    renderer_->present(fw, fh, rw);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    // A scripted click on the panel, over the mouse the backend has just read.
    if (const auto it = panelMouse_.find(frame); it != panelMouse_.end()) {
      ImGui::GetIO().MousePos = it->second.first;
      ImGui::GetIO().MouseDown[0] = it->second.second;
    }
    ImGui::NewFrame();
    panel();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    drawSeconds += window_.seconds() - drawStart;
    ++frame;
    // The window as it shows, panel included: the last frame (the last asked for, or the one
    // Esc ended on), before it is swapped away.
    if ((frame == opt_.frames || window_.shouldClose()) && !opt_.screenshot.empty())
      writePng(opt_.screenshot, renderer_->readWindow(fw, fh));
    // Up to the swap, which may wait for the display's refresh: that wait is not drawing.
    drawing = window_.seconds() - afterPhysics;
    window_.swapBuffers();
  }
  const double elapsed = window_.seconds() - start;
  if (!opt_.report.empty()) {
    ViewerState state;
    state.frames = frame;
    state.seconds = elapsed;
    state.fps = frame / std::max(elapsed, 1e-9);
    state.drawFps = frame / std::max(drawSeconds, 1e-9);
    state.paused = paused_;
    state.restarts = restarts_;
    state.speed = speed_;
    state.simTime = live_ ? live_->session->time() : 0.0;
    state.error = error_;
    int fw = 0, fh = 0;
    window_.framebufferSize(fw, fh);
    state.width = fw;
    state.height = fh;
    state.sceneWidth = rw;
    if (live_) {
      state.running = true;
      const CameraView c = camera();
      const Points& x = live_->session->data().x;
      for (int i = 0; i < live_->model.objectCount(); ++i) {
        ViewerState::Object o{live_->model.objectName(i)};
        o.visible = project(c, rw, rh, x.row(i).transpose(), o.pixelX, o.pixelY);
        o.depth = (x.row(i).transpose() - c.eye).norm();
        o.convergence = live_->model.convergence()(i, 0);
        state.objects.push_back(o);
      }
      state.contacts = static_cast<long long>(live_->session->contacts().size());
      if (picked_ >= 0) {
        const Model& m = live_->model;
        const Data& d = live_->session->data();
        state.picked =
            ViewerState::Picked{m.objectName(picked_),
                                d.v.row(picked_).norm(),
                                (d.x.row(picked_) - m.targetCenter().row(picked_)).norm(),
                                m.convergence()(picked_, 0),
                                m.objectRadius()(picked_),
                                m.mass()(picked_),
                                m.targetRadius()(picked_)};
      }
    }
    state.controls = controls_;
    writeFileAtomic(opt_.report, viewerStateJson(state));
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

// --keys: KEY@FRAME,..., so that tests drive the viewer through the same handler as a person.
std::vector<std::pair<int, int>> parseKeys(const std::string& text) {
  std::vector<std::pair<int, int>> script;
  std::stringstream keys(text);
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
    const std::string frame = at == std::string::npos ? "" : item.substr(at + 1);
    if (it == names.end() || frame.empty() ||
        frame.find_first_not_of("0123456789") != std::string::npos || frame.size() > 9) {
      throw UsageError("--keys",
                       "expected KEY@FRAME with KEY one of space right R + - T L C A V P F1 Esc "
                       "and FRAME a frame number, got \"" +
                           item + "\"");
    }
    script.emplace_back(std::stoi(frame), it->second);
  }
  return script;
}

// --clicks: X:Y@FRAME,..., left clicks at framebuffer pixels, so that tests pick objects and
// press the panel's buttons as a person does.
std::vector<ViewOptions::Click> parseClicks(const std::string& text) {
  std::vector<ViewOptions::Click> clicks;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    ViewOptions::Click c{};
    char colon = 0, at = 0, rest = 0;
    std::istringstream in(item);
    if (!(in >> c.x >> colon >> c.y >> at >> c.frame) || colon != ':' || at != '@' ||
        (in >> rest) || c.x < 0 || c.y < 0 || c.frame < 0 || !std::isfinite(c.x) ||
        !std::isfinite(c.y)) {
      throw UsageError("--clicks",
                       "expected X:Y@FRAME with X and Y pixels of the window and FRAME a frame "
                       "number, got \"" +
                           item + "\"");
    }
    clicks.push_back(c);
  }
  return clicks;
}

// A file the viewer will write must have a folder to go to, found before a window opens.
void requireFolderFor(const std::string& file, const char* option) {
  if (file.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(file).parent_path();
  const std::filesystem::path dir = parent.empty() ? "." : parent;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec) || access(dir.c_str(), W_OK) != 0) {
    throw UsageError(option, "the folder " + dir.string() +
                                 " does not exist or cannot be written; expected a file in a "
                                 "folder that can");
  }
}

int runViewer(ViewOptions options) {
  // The scenario must load and compile before a window opens: a bad file is an error, not an
  // empty window; and so is every option that `render` refuses.
  const long long mtime = mtimeOf(options.scenario);
  Scenario sc = loadScenario(options.scenario);
  applyOverrides(sc, options.controller, options.avoidance);
  try {
    SceneBuilder::requireCamera(options.camera, sc.views);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--camera", e.what());
  }
  requireFolderFor(options.screenshot, "--screenshot");
  requireFolderFor(options.report, "--report");
  options.script = parseKeys(options.keys);
  options.clickScript = parseClicks(options.clicks);
  if (options.frames > 0) {
    // Scripts that would not do what they say.
    for (const ViewOptions::Click& c : options.clickScript) {
      if (c.frame >= options.frames) {
        std::cerr << "findpath: warning: --clicks: a click at frame " << c.frame
                  << " lies past the last frame (" << options.frames - 1 << "): it is never made\n";
      }
    }
    for (const auto& [at, key] : options.script) {
      if (at >= options.frames) {
        std::cerr << "findpath: warning: --keys: a key at frame " << at
                  << " lies past the last frame (" << options.frames - 1
                  << "): it is never pressed\n";
      } else if (key == GLFW_KEY_ESCAPE && !options.screenshot.empty()) {
        std::cerr << "findpath: warning: --keys: Esc at frame " << at << " ends the run before "
                  << "frame " << options.frames << "; the screenshot shows the frame Esc ends on\n";
      }
    }
  }
  auto pool = std::make_unique<ThreadPool>(0);
  auto first = makeLive(sc, options.scenario, *pool, liveStyle(true, true));
  if (!options.quiet) noteReplacedNames("view", options.scenario, first->scene->namesReplaced());
  std::unique_ptr<Viewer> viewer;
  try {
    viewer = std::make_unique<Viewer>(options, std::move(pool), sc, std::move(first), mtime);
  } catch (const ContextError& e) {
    std::cerr << "findpath view: " << e.what()
              << ". The viewer needs a desktop; for headless output use: findpath render "
              << options.scenario << "\n";
    return 1;
  }
  return viewer->run();
}

}  // namespace

Command addView(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  ViewOptions& vw = *options;
  CLI::App* vwc = app.add_subcommand(
      "view",
      "Watch a scenario live in a window: Bullet steps in real time with the Liapunov plug-in "
      "(F1 in the window lists the keys)");
  exitCodes(vwc,
            "0 the window was closed (or --frames ran); 1 no display or OpenGL context (use "
            "findpath render); 2 bad input or usage.");
  vwc->add_option("scenario", vw.scenario, "Scenario file (reloaded when it changes)")->required();
  vwc->add_option("--controller", vw.controller, "gradient or paper")
      ->check(oneOf({"gradient", "paper"}));
  vwc->add_option("--avoidance", vw.avoidance, "point or solid")->check(oneOf({"point", "solid"}));
  vwc->add_option("--camera", vw.camera,
                  "The first view (iso, top, front, side, orbit or the scenario's)");
  vwc->add_option("--width", vw.width, "Window width (default 1280)")->check(wholeWithin(64, 8192));
  vwc->add_option("--height", vw.height, "Window height (default 720)")
      ->check(wholeWithin(64, 8192));
  vwc->add_option("--frames", vw.frames,
                  "Run N frames (1/60 s each) and exit: for scripts and tests")
      ->check(wholeWithin(1, std::numeric_limits<int>::max()));
  vwc->add_option("--screenshot", vw.screenshot, "Write the last frame to this PNG");
  vwc->add_option("--keys", vw.keys,
                  "Press keys at frames: KEY@FRAME,... (space right R + - T L C A V P F1 Esc)");
  vwc->add_option("--clicks", vw.clicks,
                  "Click the left button at window pixels at frames: X:Y@FRAME,... (a click on "
                  "an object picks it)");
  vwc->add_option("--report", vw.report, "Write the end state as JSON");
  vwc->add_flag("-q,--quiet", vw.quiet, "Print nothing but errors");
  return {vwc, [options] { return runViewer(*options); }};
}

}  // namespace findpath
