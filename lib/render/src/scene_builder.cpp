#include "findpath/render/scene_builder.hpp"

#include "findpath/core/format.hpp"
#include "findpath/core/palette.hpp"
#include "findpath/render/camera.hpp"
#include "findpath/render/renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace findpath {

namespace {

// At most this many points per trail: finer than a pixel at 1280x720 for the paper's scenes.
constexpr int kTrailPoints = 1500;
constexpr int kAllTrailPoints = 20000;
// A crowd's tails: the last 1/25 of the run (2.4 s of the 800 swap's 60, some 5 radii of way at
// its crowd's speed), in at most kTailSegments segments among them all and kTailSegment each:
// llvmpipe sets up each segment's two triangles at about a microsecond apiece, so that the
// 800 swap's 12,000 segments of 15 each cost 38 ms a frame.
constexpr double kTailShare = 1.0 / 25.0;
constexpr int kTailSegments = 4000, kTailSegment = 8;
// Positions framed by a crowd's cameras: all its objects at this many times of the run at most.
constexpr int kFramedPoints = 20000, kFramedSamples = 32;
// Paths a crowd's poster shows whole.
constexpr int kPosterPaths = 4;
// Contacts named in the alert and marked; the rest are counted.
constexpr int kShownContacts = 3;

// Label priorities (see LabelItem).
constexpr int kTickPriority = 0, kObstaclePriority = 1, kTargetPriority = 2, kObjectPriority = 3,
              kContactPriority = 4;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// 1, 2 or 5 times a power of ten, giving about `lines` divisions of `extent`.
double niceSpacing(double extent, int lines) {
  const double raw = extent / lines;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string tick(double v, double spacing) {
  const int digits = spacing >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(spacing)));
  return fixed(v, digits);
}

int sampleBefore(const Trajectory& tr, double t) {
  const auto it = std::upper_bound(tr.time.begin(), tr.time.end(), t);
  return std::max(0, static_cast<int>(it - tr.time.begin()) - 1);
}

// Where object i is at t, between the samples around it (the last sample's position after it).
Eigen::Vector3d positionAt(const Trajectory& tr, int s, double t, int i) {
  if (s + 1 >= tr.samples()) return tr.position(s).row(i).transpose();
  const double f = (t - tr.time[s]) / (tr.time[s + 1] - tr.time[s]);
  return ((1.0 - f) * tr.position(s).row(i) + f * tr.position(s + 1).row(i)).transpose();
}

Points positionsAt(const Trajectory& tr, double t) {
  const int s = sampleBefore(tr, t);
  if (s + 1 >= tr.samples()) return tr.position(s);
  const double f = (t - tr.time[s]) / (tr.time[s + 1] - tr.time[s]);
  return (1.0 - f) * tr.position(s) + f * tr.position(s + 1);
}

// A path of object i through samples first..last, at most `points` of them (and the last).
LineItem path(const Trajectory& tr, int i, int first, int last, int points, const Rgba& colour,
              float width) {
  LineItem l{{}, colour, width};
  const int stride = std::max(1, (last - first) / std::max(1, points));
  for (int s = first; s < last; s += stride)
    l.points.push_back(tr.position(s).row(i).transpose().cast<float>());
  l.points.push_back(tr.position(last).row(i).transpose().cast<float>());
  return l;
}

}  // namespace

namespace {

// Scale to the object's radius, turn +x to face the velocity (+z stays as upright as it can), move
// to the object.
Eigen::Matrix4d modelTransform(const Eigen::Vector3d& p, const Eigen::Vector3d& v, double radius) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (v.norm() > 1e-9) {
    const Eigen::Vector3d f = v.normalized();
    Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(f);
    if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitY();
    side.normalize();
    r.col(0) = f;
    r.col(1) = side;
    r.col(2) = f.cross(side);
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = radius * r;
  m.topRightCorner<3, 1>() = p;
  return m;
}

}  // namespace

Rgba SceneBuilder::objectColour(int i) {
  const auto c = objectRgb(i);
  return Rgba(c[0], c[1], c[2], 1.0f);
}

// Viridis from 0.1 to 0.85, purple to green: ordered in lightness, so that it reads in grey and
// to the colour-blind, and without its pale yellow end, which would vanish on white.
Rgba SceneBuilder::progressColour(double progress) {
  static constexpr float stops[][3] = {{0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                                       {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f},
                                       {0.128f, 0.567f, 0.551f}, {0.135f, 0.659f, 0.518f},
                                       {0.267f, 0.749f, 0.441f}};
  constexpr int last = static_cast<int>(std::size(stops)) - 1;
  const double at = std::clamp(progress, 0.0, 1.0) * last;
  const int k = std::min(last - 1, static_cast<int>(at));
  const float f = static_cast<float>(at - k);
  Rgba c(0, 0, 0, 1);
  for (int a = 0; a < 3; ++a) c(a) = (1 - f) * stops[k][a] + f * stops[k + 1][a];
  return c;
}

Rgba SceneBuilder::highlightColour(int k) {
  static constexpr float warm[][3] = {
      {0.84f, 0.15f, 0.16f}, {1.00f, 0.50f, 0.05f}, {0.89f, 0.47f, 0.76f}, {0.55f, 0.34f, 0.29f}};
  const float* c = warm[k % std::size(warm)];
  return Rgba(c[0], c[1], c[2], 1.0f);
}

// 0 at the start, 1 in the target: the share of the start's distance to the target centre
// covered (an object that moved away counts 0).
double SceneBuilder::progress(int i, const Eigen::Vector3d& x) const {
  const Eigen::Vector3d p = model_.targetCenter().row(i).transpose();
  const double d = (x - p).norm(), r = model_.targetRadius()(i);
  if (d <= r) return 1.0;
  const double d0 = (model_.initialState().position.row(i).transpose() - p).norm();
  return d0 <= r ? 0.0 : std::clamp((d0 - d) / (d0 - r), 0.0, 1.0);
}

SceneBuilder::SceneBuilder(const Model& model, const Trajectory& trajectory, const Report& report,
                           const std::vector<ContactEvent>* contacts, std::vector<ViewSpec> views,
                           SceneStyle style)
    : model_(model),
      tr_(trajectory),
      report_(report),
      contacts_(contacts),
      views_(std::move(views)),
      style_(std::move(style)) {
  // Every name as it is drawn: shortened when long; its field when the font cannot draw it.
  const int n = model.objectCount();
  const auto& obstacles = model.obstacles();
  std::vector<std::string> names{model.name()}, fields{"name"};
  for (int i = 0; i < n; ++i) {
    names.push_back(model.objectName(i));
    fields.push_back("objects[" + std::to_string(i) + "]");
  }
  for (int i = 0; i < n; ++i) {
    names.push_back(model.fixedName(i));
    fields.push_back("objects[" + std::to_string(i) + "].target");
  }
  for (size_t q = 0; q < obstacles.size(); ++q) {
    names.push_back(obstacles[q].name);
    fields.push_back("obstacles[" + std::to_string(q) + "]");
  }
  const std::vector<std::string> missing = lettersMissingEach(names);
  std::vector<std::string> shown(names.size());
  for (size_t k = 0; k < names.size(); ++k) {
    if (missing[k].empty()) {
      shown[k] = shortenText(names[k], kLabelColumns);
    } else {
      shown[k] = fields[k];
      replaced_.push_back("\"" + names[k] + "\" (" + fields[k] + (k == 0 ? "" : ".name") + ") as " +
                          fields[k]);
    }
  }
  title_ = shown[0];
  objectLabels_.assign(shown.begin() + 1, shown.begin() + 1 + n);
  targetLabels_.assign(shown.begin() + 1 + n, shown.begin() + 1 + 2 * n);
  obstacleLabels_.assign(shown.begin() + 1 + 2 * n, shown.end());
  for (int i = 0; i < n; ++i) contactLabels_[model.objectName(i)] = objectLabels_[i];
  for (size_t q = 0; q < obstacles.size(); ++q)
    contactLabels_[obstacles[q].name] = obstacleLabels_[q];
  lo_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi_ = -lo_;
  const double rmax = model.objectRadius().maxCoeff();
  for (int s = 0; s < tr_.samples(); ++s) {
    lo_ = lo_.cwiseMin(tr_.position(s).colwise().minCoeff().transpose() -
                       Eigen::Vector3d::Constant(rmax));
    hi_ = hi_.cwiseMax(tr_.position(s).colwise().maxCoeff().transpose() +
                       Eigen::Vector3d::Constant(rmax));
  }
  for (int k = 0; k < model.fixedCount(); ++k) {
    const Eigen::Vector3d c = model.fixedCenter().row(k).transpose();
    const double r = model.fixedRadius()(k);
    lo_ = lo_.cwiseMin(c - Eigen::Vector3d::Constant(r));
    hi_ = hi_.cwiseMax(c + Eigen::Vector3d::Constant(r));
  }
  spacing_ = niceSpacing(std::max(hi_(0) - lo_(0), hi_(1) - lo_(1)), 8);
  zSpacing_ = niceSpacing(std::max(hi_(2) - lo_(2), spacing_), 4);
  boxLo_ << std::floor(lo_(0) / spacing_) * spacing_, std::floor(lo_(1) / spacing_) * spacing_,
      std::floor(lo_(2) / zSpacing_) * zSpacing_;
  boxHi_ << std::ceil(hi_(0) / spacing_) * spacing_, std::ceil(hi_(1) / spacing_) * spacing_,
      std::max(boxLo_(2) + zSpacing_, std::ceil(hi_(2) / zSpacing_) * zSpacing_);
  if (!crowd()) {
    for (int corner = 0; corner < 8; ++corner) {
      framed_.emplace_back((corner & 1) ? boxHi_(0) : boxLo_(0),
                           (corner & 2) ? boxHi_(1) : boxLo_(1),
                           (corner & 4) ? boxHi_(2) : boxLo_(2));
    }
    return;
  }
  // A crowd is framed on where its objects are over the run, not on the box around them: a
  // sphere of objects fills a frame that its box's corners would leave two thirds empty.
  const int times = std::clamp(kFramedPoints / n, 2, kFramedSamples);
  for (int k = 0; k < times; ++k) {
    const int s =
        static_cast<int>(std::lround(static_cast<double>(k) * (tr_.samples() - 1) / (times - 1)));
    for (int i = 0; i < n; ++i) framed_.push_back(tr_.position(s).row(i).transpose());
  }
  for (int i = 0; i < n; ++i) framed_.push_back(model.targetCenter().row(i).transpose());
  for (int k = n; k < model.fixedCount(); ++k) {
    if (model.fixedOwner(k) >= 0 && model.obstacles()[model.fixedOwner(k)].isMesh()) continue;
    for (int a = 0; a < 3; ++a) {
      for (double side : {-1.0, 1.0}) {
        framed_.push_back(model.fixedCenter().row(k).transpose() +
                          side * model.fixedRadius()(k) * Eigen::Vector3d::Unit(a));
      }
    }
  }
  for (const ObstacleSpec& ob : model.obstacles()) {
    if (!ob.isMesh()) continue;
    framed_.push_back(ob.mesh.vertices.colwise().minCoeff().transpose());
    framed_.push_back(ob.mesh.vertices.colwise().maxCoeff().transpose());
  }
}

SceneMeshes::SceneMeshes(MeshStore& store, const Model& model) : store_(store) {
  for (const ObstacleSpec& ob : model.obstacles())
    obstacles.push_back(ob.isMesh() ? store_.createMesh(ob.mesh) : MeshHandle{});
  for (int k = 0; k < model.modelCount(); ++k) models.push_back(store_.createMesh(model.model(k)));
}

SceneMeshes::~SceneMeshes() {
  for (const auto* list : {&obstacles, &models}) {
    for (MeshHandle h : *list) store_.destroyMesh(h);
  }
}

void SceneBuilder::useMeshes(const SceneMeshes& meshes) {
  obstacleMeshes_ = meshes.obstacles;
  modelMeshes_ = meshes.models;
}

bool SceneBuilder::showObjectLabels() const {
  if (!style_.labels || style_.names == Labels::None) return false;
  return style_.names != Labels::Auto || !crowd();
}

bool SceneBuilder::showTargetLabels() const {
  if (!style_.labels) return false;
  if (style_.names == Labels::Auto) return !crowd();
  return style_.names == Labels::All;
}

bool SceneBuilder::showObstacleLabels() const {
  if (!style_.labels) return false;
  if (style_.names == Labels::Auto) {
    return model_.objectCount() + model_.obstacleCount() <= kFewObjects;
  }
  return style_.names == Labels::All;
}

void SceneBuilder::addGrid(SceneView& v) const {
  const double sp = spacing_, zr = zSpacing_;
  const double x0 = boxLo_(0), x1 = boxHi_(0), y0 = boxLo_(1), y1 = boxHi_(1);
  const double z0 = boxLo_(2), z1 = boxHi_(2);
  const Rgba gridColour(0.80f, 0.80f, 0.82f, 1.0f), axisColour(0.25f, 0.25f, 0.28f, 1.0f);
  const Rgba tickColour(0.30f, 0.30f, 0.33f, 1.0f);
  auto line = [&](Eigen::Vector3d a, Eigen::Vector3d b, const Rgba& c, float w) {
    v.lines.push_back({{a.cast<float>(), b.cast<float>()}, c, w});
  };
  for (double x = x0; x <= x1 + 1e-9 * sp; x += sp) {
    line({x, y0, z0}, {x, y1, z0}, gridColour, 1.0f);
    v.labels.push_back({{x, y0, z0}, tick(x, sp), tickColour, -8.0f, 14.0f, kTickPriority});
  }
  for (double y = y0; y <= y1 + 1e-9 * sp; y += sp) {
    line({x0, y, z0}, {x1, y, z0}, gridColour, 1.0f);
    v.labels.push_back({{x1, y, z0}, tick(y, sp), tickColour, 8.0f, 0.0f, kTickPriority});
  }
  line({x0, y0, z0}, {x1, y0, z0}, axisColour, 2.0f);
  line({x1, y0, z0}, {x1, y1, z0}, axisColour, 2.0f);
  line({x0, y0, z0}, {x0, y0, z1}, axisColour, 2.0f);
  for (double z = z0; z <= z1 + 1e-9 * zr; z += zr) {
    v.labels.push_back({{x0, y0, z}, tick(z, zr), tickColour, -36.0f, 0.0f, kTickPriority});
  }
  v.labels.push_back({{0.5 * (x0 + x1), y0, z0}, "x", axisColour, 0.0f, 34.0f, kTickPriority});
  v.labels.push_back({{x1, 0.5 * (y0 + y1), z0}, "y", axisColour, 44.0f, 0.0f, kTickPriority});
  v.labels.push_back({{x0, y0, z1}, "z", axisColour, -6.0f, -22.0f, kTickPriority});
}

void SceneBuilder::addStatic(SceneView& v) const {
  if (style_.grid && !crowd()) addGrid(v);
  const int n = model_.objectCount();
  for (int q = 0; q < model_.obstacleCount(); ++q) {
    const ObstacleSpec& ob = model_.obstacles()[q];
    if (!ob.isMesh()) continue;
    if (q < static_cast<int>(obstacleMeshes_.size())) {
      v.meshes.push_back({obstacleMeshes_[q], Eigen::Matrix4d::Identity(),
                          Rgba(ob.mesh.colour(0), ob.mesh.colour(1), ob.mesh.colour(2), 1.0f)});
    }
    if (showObstacleLabels()) {
      const Eigen::Vector3d top = ob.mesh.vertices.colwise().maxCoeff().transpose();
      const Eigen::Vector3d mid = 0.5 * (ob.mesh.vertices.colwise().minCoeff().transpose() + top);
      v.labels.push_back({Eigen::Vector3d(mid(0), mid(1), top(2)), obstacleLabels_[q],
                          Rgba(0.3f, 0.3f, 0.33f, 1.0f), 0.0f, -12.0f, kObstaclePriority});
    }
  }
  for (int k = 0; k < model_.fixedCount(); ++k) {
    // A mesh's cover spheres are the controller's business: the mesh itself is drawn. A crowd's
    // targets are not drawn (but the highlighted objects'): the colours say how far each object
    // is from its own, and 800 translucent spheres hid the crowd and doubled a frame's time.
    if (model_.fixedOwner(k) >= 0 && model_.obstacles()[model_.fixedOwner(k)].isMesh()) continue;
    if (k < n && crowd()) continue;
    Rgba c = k < n ? objectColour(k) : Rgba(0.55f, 0.55f, 0.58f, 1.0f);
    c(3) = k < n ? 0.28f : 0.9f;
    const Eigen::Vector3d center = model_.fixedCenter().row(k).transpose();
    v.spheres.push_back({center, model_.fixedRadius()(k), c});
    if (k < n ? showTargetLabels() : showObstacleLabels()) {
      Rgba lc = k < n ? objectColour(k) : Rgba(0.3f, 0.3f, 0.33f, 1.0f);
      v.labels.push_back(
          {center, fixedLabel(k), lc, 12.0f, 12.0f, k < n ? kTargetPriority : kObstaclePriority});
    }
  }
  if (style_.ghost) {
    for (int i = 0; i < n; ++i) {
      Rgba c = crowd() ? Rgba(0.5f, 0.5f, 0.55f, 1.0f) : objectColour(i);
      c(3) = crowd() ? 0.08f : 0.3f;
      v.lines.push_back(path(tr_, i, 0, tr_.samples() - 1,
                             crowd() ? kAllTrailPoints / n : kTrailPoints, c, 1.5f));
    }
  }
}

SceneView SceneBuilder::frame(double t, const CameraView& camera) const {
  return compose(tr_, sampleBefore(tr_, t), positionsAt(tr_, t), t,
                 report_.series.clearanceSolid.empty()
                     ? std::nullopt
                     : std::optional(report_.series.clearanceSolid.minimumUntil(t)),
                 contacts_, camera, style_.highlight, false);
}

SceneView SceneBuilder::liveFrame(const Trajectory& live, const std::vector<ContactEvent>& contacts,
                                  std::optional<double> closestSoFar,
                                  const CameraView& camera) const {
  const int last = live.samples() - 1;
  return compose(live, last, live.position(last), live.time[last], closestSoFar, &contacts, camera,
                 style_.highlight, false);
}

// Each object's way over the last moments, fading out behind it, through positions at equal
// times (so that a tail slides along with its object instead of jumping from sample to sample).
void SceneBuilder::addTails(SceneView& v, const Trajectory& trail, const Points& x, double t,
                            const std::vector<Rgba>& colours) const {
  const int n = model_.objectCount();
  const double from = std::max(trail.time.front(), t - kTailShare * model_.duration());
  if (t - from <= 1e-9) return;
  // Segments shared out among the tails: a larger crowd gets coarser ones, not a slower frame.
  const int points = 1 + std::clamp(kTailSegments / n, 1, kTailSegment);
  std::vector<std::pair<int, double>> at(points - 1);  // the sample before each point, its t
  for (int k = 0; k + 1 < points; ++k) {
    const double tk = from + (t - from) * k / (points - 1);
    at[k] = {sampleBefore(trail, tk), tk};
  }
  for (int i = 0; i < n; ++i) {
    LineItem l{{}, colours[i], 1.5f, true};
    l.colour(3) = 0.8f;
    l.points.reserve(points);
    for (const auto& [s, tk] : at) l.points.push_back(positionAt(trail, s, tk, i).cast<float>());
    l.points.push_back(x.row(i).transpose().cast<float>());
    v.lines.push_back(std::move(l));
  }
}

// The highlighted objects' paths, bold, and their names: so far, named where they are; or
// (`wholePaths`) over the whole run, from a faint sphere where they started, named there. In a
// crowd also their targets, in their colours.
void SceneBuilder::addHighlights(SceneView& v, const Trajectory& trail, int last, const Points& x,
                                 const std::vector<int>& highlight, bool wholePaths) const {
  const int n = model_.objectCount();
  for (size_t k = 0; k < highlight.size(); ++k) {
    const int i = highlight[k];
    if (i < 0 || i >= n) continue;
    const Rgba c = crowd() ? highlightColour(static_cast<int>(k)) : objectColour(i);
    LineItem l = path(trail, i, 0, wholePaths ? trail.samples() - 1 : last, kTrailPoints, c,
                      crowd() ? 3.0f : 5.0f);
    if (!wholePaths) l.points.push_back(x.row(i).transpose().cast<float>());
    // Over the crowd, so that the path shows through it.
    l.onTop = crowd();
    v.lines.push_back(std::move(l));
    const Eigen::Vector3d start = trail.position(0).row(i).transpose();
    if (wholePaths) {
      Rgba faint = c;
      faint(3) = 0.45f;
      v.spheres.push_back({start, model_.objectRadius()(i), faint});
    }
    if (!crowd()) continue;
    Rgba target = c;
    target(3) = 0.35f;
    v.spheres.push_back(
        {model_.targetCenter().row(i).transpose(), model_.targetRadius()(i), target});
    if (style_.labels) {
      v.labels.push_back({wholePaths ? start : Eigen::Vector3d(x.row(i).transpose()),
                          objectLabels_[i], c, 14.0f, -14.0f, kObjectPriority, true});
    }
  }
}

SceneView SceneBuilder::compose(const Trajectory& trail, int last, const Points& x, double t,
                                std::optional<double> closest,
                                const std::vector<ContactEvent>* contacts, const CameraView& camera,
                                const std::vector<int>& highlight, bool wholePaths) const {
  SceneView v;
  v.camera = camera;
  addStatic(v);
  const int n = model_.objectCount();
  std::vector<Rgba> colours(n);
  int home = 0;
  for (int i = 0; i < n; ++i) {
    if (!crowd()) {
      colours[i] = objectColour(i);
      continue;
    }
    const double p = progress(i, x.row(i).transpose());
    home += p >= 1.0;
    colours[i] = progressColour(p);
  }
  for (size_t k = 0; crowd() && k < highlight.size(); ++k) {
    if (highlight[k] >= 0 && highlight[k] < n)
      colours[highlight[k]] = highlightColour(static_cast<int>(k));
  }
  // Trails share a budget of points: a crowd gets coarser trails, not a slower frame.
  const int stride =
      std::max({1, trail.samples() / kTrailPoints, trail.samples() * n / kAllTrailPoints});
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = x.row(i).transpose();
    const int shape = model_.objectModelIndex(i);
    if (shape >= 0 && shape < static_cast<int>(modelMeshes_.size())) {
      v.meshes.push_back(
          {modelMeshes_[shape],
           modelTransform(p, trail.velocity(last).row(i).transpose(), model_.objectRadius()(i)),
           colours[i]});
    } else {
      v.spheres.push_back({p, model_.objectRadius()(i), colours[i]});
    }
    if (showObjectLabels())
      v.labels.push_back({p, objectLabels_[i], colours[i], 14.0f, -14.0f, kObjectPriority});
    if (style_.trails && !crowd()) {
      LineItem l{{}, colours[i], 2.5f};
      for (int s = 0; s <= last; s += stride)
        l.points.push_back(trail.position(s).row(i).transpose().cast<float>());
      l.points.push_back(p.cast<float>());
      v.lines.push_back(std::move(l));
    }
  }
  if (style_.trails && crowd()) addTails(v, trail, x, t, colours);
  addHighlights(v, trail, last, x, highlight, wholePaths);
  v.overlay.push_back("t = " + fixed(t, 2) + " s");
  v.overlay.push_back(std::string(toString(model_.controller())) + " controller, " +
                      toString(model_.avoidance()) + " avoidance" +
                      (style_.engine.empty() ? "" : ", " + style_.engine));
  if (closest)
    v.overlay.push_back("closest so far: " + fixed(*closest, 2) + " (surface to surface)");
  if (crowd()) {
    v.overlay.push_back(std::to_string(home) + " of " + std::to_string(n) +
                        " objects in their targets");
    v.colourBar.title = "progress to target";
    for (int k = 0; k <= 24; ++k) v.colourBar.colours.push_back(progressColour(k / 24.0));
    v.colourBar.low = "start";
    v.colourBar.high = "arrived";
    v.scaleBar = niceSpacing((hi_ - lo_).maxCoeff(), 6);
  }
  if (contacts != nullptr) {
    std::string touching;
    int now = 0;
    for (const ContactEvent& c : *contacts) {
      if (c.tStart <= t + 1e-9 && t <= c.tEnd + 1e-9) {
        v.spheres.push_back(
            {c.where, 0.5 * model_.objectRadius().minCoeff(), Rgba(0.9f, 0.05f, 0.05f, 1.0f)});
        if (now++ >= kShownContacts) continue;
        touching += (touching.empty() ? "" : ", ") + contactLabel(c.a) + "-" + contactLabel(c.b);
        // The point lies inside both spheres: a label on top shows where.
        v.labels.push_back(
            {c.where, "x contact", Rgba(0.85f, 0.0f, 0.0f, 1.0f), -5.0f, 18.0f, kContactPriority});
      }
    }
    if (now > kShownContacts) touching += " and " + std::to_string(now - kShownContacts) + " more";
    if (!touching.empty()) v.alert = "CONTACT " + touching;
  }
  return v;
}

const std::string& SceneBuilder::fixedLabel(int k) const {
  const int owner = model_.fixedOwner(k);
  return owner < 0 ? targetLabels_[k] : obstacleLabels_[owner];
}

const std::string& SceneBuilder::contactLabel(const std::string& name) const {
  const auto it = contactLabels_.find(name);
  return it == contactLabels_.end() ? name : it->second;
}

double SceneBuilder::posterTime() const {
  int best = 0;
  double tightest = std::numeric_limits<double>::infinity();
  for (int s = 0; s < tr_.samples(); ++s) {
    const Trajectory::View x = tr_.position(s);
    const double spread = (x.rowwise() - x.colwise().mean()).squaredNorm();
    if (spread < tightest) tightest = spread, best = s;
  }
  return tr_.time[best];
}

std::vector<int> SceneBuilder::posterPaths() const {
  const int n = model_.objectCount();
  // The last to arrive, or, where some never did, the one that ended farthest from its target.
  int first = 0;
  double latest = -1.0;
  for (int i = 0; i < n && static_cast<int>(report_.objects.size()) == n; ++i) {
    const ObjectResult& o = report_.objects[i];
    const double when =
        o.timeToTarget ? *o.timeToTarget : model_.duration() + o.finalDistanceToTarget;
    if (when > latest) latest = when, first = i;
  }
  const Trajectory::View start = tr_.position(0);
  std::vector<int> chosen = {first};
  Eigen::VectorXd nearest = (start.rowwise() - start.row(first)).rowwise().norm();
  while (static_cast<int>(chosen.size()) < std::min(kPosterPaths, n)) {
    Eigen::Index far;
    nearest.maxCoeff(&far);
    chosen.push_back(static_cast<int>(far));
    nearest = nearest.cwiseMin((start.rowwise() - start.row(far)).rowwise().norm());
  }
  return chosen;
}

SceneView SceneBuilder::poster(const CameraView& camera) const {
  SceneView v;
  if (!crowd()) {
    v = frame(tr_.time.back(), camera);
    v.overlay = {title_ + ": " + toString(model_.controller()) + " controller, " +
                 toString(model_.avoidance()) + " avoidance, t = 0 to " +
                 fixed(tr_.time.back(), 1) + " s"};
    // Where each object started, as a small faint sphere.
    for (int i = 0; i < model_.objectCount(); ++i) {
      Rgba c = objectColour(i);
      c(3) = 0.45f;
      v.spheres.push_back({tr_.position(0).row(i).transpose(), model_.objectRadius()(i), c});
    }
  } else {
    // The crowd where it is densest, and the whole paths of a few of its objects through it.
    const double t = posterTime();
    const std::vector<int> paths = style_.highlight.empty() ? posterPaths() : style_.highlight;
    v = compose(tr_, sampleBefore(tr_, t), positionsAt(tr_, t), t, std::nullopt, nullptr, camera,
                paths, true);
    std::string names;
    for (int i : paths) {
      if (i >= 0 && i < model_.objectCount())
        names += (names.empty() ? "" : ", ") + objectLabels_[i];
    }
    v.overlay = {title_ + ": " + toString(model_.controller()) + " controller, " +
                     toString(model_.avoidance()) + " avoidance",
                 "the crowd at t = " + fixed(t, 1) + " s, when closest together",
                 "paths of " + names,
                 "from start (faint) to target, 0 to " + fixed(tr_.time.back(), 1) + " s"};
  }
  if (contacts_ != nullptr && !contacts_->empty()) {
    v.alert = std::to_string(contacts_->size()) + " CONTACT" + (contacts_->size() > 1 ? "S" : "");
    for (const ContactEvent& c : *contacts_) {
      v.spheres.push_back(
          {c.where, 0.5 * model_.objectRadius().minCoeff(), Rgba(0.9f, 0.05f, 0.05f, 1.0f)});
    }
  } else {
    v.alert.clear();
  }
  return v;
}

std::vector<std::string> SceneBuilder::cameraNames(const std::vector<ViewSpec>& views) {
  std::vector<std::string> names = {"iso", "top", "front", "side", "orbit"};
  for (const ViewSpec& v : views) names.push_back(v.name);
  return names;
}

std::vector<std::string> SceneBuilder::cameraNames() const {
  return cameraNames(views_);
}

void SceneBuilder::requireCamera(const std::string& name, const std::vector<ViewSpec>& views) {
  const std::vector<std::string> all = cameraNames(views);
  if (std::find(all.begin(), all.end(), name) != all.end()) return;
  std::string names;
  for (const std::string& n : all) names += (names.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown camera \"" + name + "\" (expected one of: " + names + ")");
}

CameraView SceneBuilder::camera(const std::string& name, double t, double aspect) const {
  for (const ViewSpec& v : views_) {
    if (v.name == name) return {v.eye, v.lookAt, Eigen::Vector3d::UnitZ(), v.fov};
  }
  CameraView c;
  // Views along an axis look through a narrow field, from far: nearly orthographic, so that the
  // near side of the box does not dwarf the far one and the scene fills the picture.
  const bool along = name == "top" || name == "front" || name == "side";
  c.fovY = along ? 8.0 : 35.0;
  const Eigen::Vector3d center = 0.5 * (boxLo_ + boxHi_);
  const double radius = 0.5 * (boxHi_ - boxLo_).norm();
  // Far enough that the bounding sphere fits the vertical field of view, with room for labels.
  const double dist = 1.15 * radius / std::sin(0.5 * c.fovY * M_PI / 180.0);
  Eigen::Vector3d dir;
  if (name == "iso") {
    dir = Eigen::Vector3d(0.55, -1.0, 0.75);
  } else if (name == "top") {
    dir = Eigen::Vector3d(0, 0, 1);
    c.up = Eigen::Vector3d::UnitY();
  } else if (name == "front") {
    dir = Eigen::Vector3d(0, -1, 0.08);
  } else if (name == "side") {
    dir = Eigen::Vector3d(1, 0, 0.08);
  } else if (name == "orbit") {
    const double a = -M_PI / 3 + 2.0 * M_PI * t / 40.0;
    dir = Eigen::Vector3d(std::cos(a), std::sin(a), 0.7);
  } else {
    requireCamera(name, views_);
  }
  c.target = center;
  c.eye = center + dist * dir.normalized();
  return fit(c, aspect);
}

// Moves the camera along its view direction and sideways until what it frames (framed_) fills
// about 80% of the image and sits in its middle (a few rounds: perspective is not linear).
CameraView SceneBuilder::fit(CameraView c, double aspect) const {
  const int h = 1000, w = static_cast<int>(std::lround(aspect * h));
  for (int round = 0; round < 6; ++round) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    const Eigen::Matrix4d vp = viewProjection(c, w, h);
    for (const Eigen::Vector3d& p : framed_) {
      double x, y;
      if (!project(vp, w, h, p, x, y)) {
        x0 = -1e300;  // behind the camera: back off and measure again
        break;
      }
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    const Eigen::Vector3d fwd = (c.target - c.eye).normalized();
    if (x0 == -1e300) {
      c.eye = c.target - 2.0 * (c.target - c.eye);
      continue;
    }
    const Eigen::Vector3d right = fwd.cross(c.up).normalized(), up = right.cross(fwd);
    const double d = (c.target - c.eye).norm();
    const double perPixel = 2.0 * d * std::tan(0.5 * c.fovY * M_PI / 180.0) / h;
    const Eigen::Vector3d shift =
        perPixel * (right * (0.5 * (x0 + x1) - 0.5 * w) - up * (0.5 * (y0 + y1) - 0.5 * h));
    c.target += shift;
    c.eye += shift;
    const double fill = std::max((x1 - x0) / w, (y1 - y0) / h);
    c.eye = c.target - fwd * d * fill / 0.8;
  }
  return c;
}

}  // namespace findpath
