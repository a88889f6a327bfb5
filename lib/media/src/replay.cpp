#include "findpath/media/replay.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <unordered_map>

#include "base64.hpp"
#include "findpath/io/errors.hpp"
#include "findpath/io/output.hpp"
#include "findpath/io/trajectory_reader.hpp"
#include "findpath/media/png.hpp"
#include "replay_script.hpp"

namespace findpath {

namespace {

constexpr double kLevels = 65535.0;  // uint16
// Bytes of one object in one sample: x, y, z, the speed and |u|, 16 bits each, then base64's 4/3.
constexpr double kSampleBytes = 10.0 * 4.0 / 3.0;
// The closest pair is looked for among at most this many objects (a grid's search, each sample).
constexpr int kClosestObjects = 20000;
// Bullet's contacts marked in the scene; the rest are counted.
constexpr size_t kShownContacts = 10000;

using Json = nlohmann::json;

// Copies a file of Debian's libjs-three beside the page.
void copyLibrary(const char* from, const std::filesystem::path& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) {
    throw MediaError(std::string(from) +
                     ": three.js is not installed (Debian: apt-get install libjs-three); the "
                     "page's 3D replay needs it");
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  writeFileAtomic(to, bytes);
}

Json vec(const Eigen::Vector3d& v) {
  return Json::array({v(0), v(1), v(2)});
}

Json camera(const ReplayCamera& c) {
  return {{"name", c.name},
          {"eye", vec(c.eye)},
          {"target", vec(c.target)},
          {"up", vec(c.up)},
          {"fov", c.fovY}};
}

// The closest pair of objects, surface to surface, at positions x: a grid of cells as large as
// the typical spacing, each object against those in its own and the 26 cells around it (every
// pair nearer than a cell's side is met). a < 0: none found.
struct Pair {
  int a = -1, b = -1;
  double value = std::numeric_limits<double>::infinity();
};
Pair closestPair(const Points& x, const Eigen::VectorXd& radius, const Eigen::Vector3d& lo,
                 const Eigen::Vector3d& hi) {
  const int n = static_cast<int>(x.rows());
  Pair best;
  auto consider = [&](int i, int j) {
    const double d = (x.row(i) - x.row(j)).norm() - radius(i) - radius(j);
    if (d < best.value) best = {i, j, d};
  };
  if (n <= 64) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) consider(i, j);
    }
    return best;
  }
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-9);
  const double cell = std::max(4.0 * radius.maxCoeff(), std::cbrt(extent.prod() / n));
  auto key = [&](long long cx, long long cy, long long cz) {
    return (cx & 0x1fffff) | (cy & 0x1fffff) << 21 | (cz & 0x1fffff) << 42;
  };
  auto coord = [&](int i, int a) { return static_cast<long long>((x(i, a) - lo(a)) / cell); };
  std::unordered_map<long long, std::vector<int>> cells;
  cells.reserve(n);
  for (int i = 0; i < n; ++i) cells[key(coord(i, 0), coord(i, 1), coord(i, 2))].push_back(i);
  for (int i = 0; i < n; ++i) {
    const long long cx = coord(i, 0), cy = coord(i, 1), cz = coord(i, 2);
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (int j : it->second) {
            if (j > i) consider(i, j);
          }
        }
      }
    }
  }
  return best;
}

}  // namespace

std::vector<int> replaySamples(int written, int objects) {
  const int fit = std::max(2, static_cast<int>(replayBudget(objects) / (kSampleBytes * objects)));
  std::vector<int> chosen;
  for (int k = 0, keep = std::min(written, fit); k < keep; ++k) {
    chosen.push_back(keep == written ? k
                                     : static_cast<int>(std::lround(static_cast<double>(k) *
                                                                    (written - 1) / (keep - 1))));
  }
  return chosen;
}

double replayBudget(int objects) {
  return std::min(180e6, 40e6 + 1550.0 * std::max(0, objects - 10000));
}

ReplaySummary writeReplay(const std::filesystem::path& dir, const Model& model,
                          const ReplayLook& look) {
  const std::filesystem::path out = dir / "replay";
  prepareOutputDir(out);
  copyLibrary(FINDPATH_THREE_JS, out / "three.min.js");
  copyLibrary(FINDPATH_ORBIT_CONTROLS_JS, out / "OrbitControls.js");
  writeFileAtomic(out / "replay.js", kReplayScript);

  const int n = model.objectCount();
  TrajectoryReader reader(dir, n);
  if (reader.samples() == 0) throw OutputError(reader.file().string() + ": holds no samples");
  const std::vector<int> chosen = replaySamples(reader.samples(), n);
  // The first pass: the box the objects moved in, their top speed and largest |u|, over the kept
  // samples.
  Points x, v, u;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  double topSpeed = 0.0, topControl = 0.0;
  for (int s : chosen) {
    reader.read(s, x, v, u);
    lo = lo.cwiseMin(x.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(x.colwise().maxCoeff().transpose());
    topSpeed = std::max(topSpeed, v.rowwise().norm().maxCoeff());
    topControl = std::max(topControl, u.rowwise().norm().maxCoeff());
  }
  const Eigen::Vector3d step = ((hi - lo) / kLevels).cwiseMax(1e-12);
  const double speedStep = std::max(topSpeed / kLevels, 1e-12);
  const double controlStep = std::max(topControl / kLevels, 1e-12);

  Json meta;
  meta["name"] = model.name();
  meta["objects"] = n;
  meta["crowd"] = look.crowd;
  meta["duration"] = model.duration();
  meta["lo"] = vec(lo);
  meta["step"] = vec(step);
  meta["speedStep"] = speedStep;
  meta["controlStep"] = controlStep;
  meta["written"] = reader.samples();
  Json names = Json::array(), radii = Json::array(), targets = Json::array(),
       targetRadii = Json::array(), colours = Json::array();
  for (int i = 0; i < n; ++i) {
    names.push_back(model.objectName(i));
    radii.push_back(model.objectRadius()(i));
    for (int a = 0; a < 3; ++a) targets.push_back(model.targetCenter()(i, a));
    targetRadii.push_back(model.targetRadius()(i));
  }
  for (const auto& c : look.objectColours) colours.push_back({c[0], c[1], c[2]});
  meta["names"] = std::move(names);
  meta["radii"] = std::move(radii);
  meta["targets"] = std::move(targets);
  meta["targetRadii"] = std::move(targetRadii);
  meta["colours"] = std::move(colours);
  // Each object's limits (null: none), where the run has any.
  Json topSpeeds = Json::array(), topControls = Json::array();
  auto limit = [](double l) { return std::isfinite(l) ? Json(l) : Json(); };
  for (int i = 0; model.limited() && i < n; ++i) {
    topSpeeds.push_back(limit(model.maxSpeed()(i)));
    topControls.push_back(limit(model.maxAcceleration()(i)));
  }
  meta["maxSpeed"] = std::move(topSpeeds);
  meta["maxAcceleration"] = std::move(topControls);
  meta["progressColours"] = Json::array();
  for (const auto& c : look.progressColours) meta["progressColours"].push_back({c[0], c[1], c[2]});
  // Fixed obstacles (a mesh's cover spheres are the controller's: the mesh itself is drawn).
  meta["spheres"] = Json::array();
  for (int k = n; k < model.fixedCount(); ++k) {
    if (model.fixedOwner(k) >= 0 && model.obstacles()[model.fixedOwner(k)].isMesh()) continue;
    meta["spheres"].push_back({{"name", model.fixedName(k)},
                               {"center", vec(model.fixedCenter().row(k).transpose())},
                               {"radius", model.fixedRadius()(k)}});
  }
  meta["meshes"] = Json::array();
  for (const ObstacleSpec& ob : model.obstacles()) {
    if (!ob.isMesh()) continue;
    Json vertices = Json::array(), triangles = Json::array();
    for (Eigen::Index r = 0; r < ob.mesh.vertices.rows(); ++r) {
      for (int a = 0; a < 3; ++a) vertices.push_back(static_cast<float>(ob.mesh.vertices(r, a)));
    }
    for (Eigen::Index r = 0; r < ob.mesh.triangles.rows(); ++r) {
      for (int a = 0; a < 3; ++a) triangles.push_back(ob.mesh.triangles(r, a));
    }
    meta["meshes"].push_back({{"name", ob.name},
                              {"colour", {ob.mesh.colour(0), ob.mesh.colour(1), ob.mesh.colour(2)}},
                              {"vertices", std::move(vertices)},
                              {"triangles", std::move(triangles)}});
  }
  meta["cameras"] = Json::array();
  for (const ReplayCamera& c : look.cameras) meta["cameras"].push_back(camera(c));
  if (look.poster) {
    Json vp = Json::array();
    for (int k = 0; k < 16; ++k) vp.push_back(look.poster->viewProjection(k % 4, k / 4));
    meta["poster"] = {{"camera", camera(look.poster->camera)},
                      {"viewProjection", std::move(vp)},
                      {"width", look.poster->width},
                      {"height", look.poster->height},
                      {"t", look.poster->t}};
  }
  meta["contacts"] = Json::array();
  for (size_t k = 0; k < std::min(look.contacts.size(), kShownContacts); ++k) {
    const ContactEvent& c = look.contacts[k];
    meta["contacts"].push_back({{"a", c.a},
                                {"b", c.b},
                                {"tStart", c.tStart},
                                {"tEnd", c.tEnd},
                                {"depth", c.maxDepth},
                                {"where", vec(c.where)}});
  }
  meta["contactCount"] = look.contacts.size();
  meta["timeToTarget"] = Json::array();
  for (const std::optional<double>& t : look.timeToTarget)
    meta["timeToTarget"].push_back(t ? Json(*t) : Json());
  ReplaySummary summary;
  summary.samples = static_cast<int>(chosen.size());
  summary.written = reader.samples();
  summary.quantum = step.maxCoeff();
  if (summary.samples < summary.written) {
    summary.subsample = "subsampled in time: " + std::to_string(summary.samples) + " of the " +
                        std::to_string(summary.written) +
                        " samples written, to keep the replay's data within " +
                        std::to_string(static_cast<long long>(replayBudget(n) / 1e6)) + " MB";
  }
  meta["subsample"] = summary.subsample;

  // The second pass: each kept sample quantized and written, and the closest pair so far.
  AtomicFile data(out / "data.js");
  {
    std::ofstream js(data.temp(), std::ios::binary);
    Json times = Json::array(), closest = Json::array();
    js << "window.findpathReplayData = {\"frames\": [\n";
    std::string bytes(static_cast<size_t>(n) * 10, '\0');
    Pair soFar;
    for (size_t k = 0; k < chosen.size(); ++k) {
      reader.read(chosen[k], x, v, u);
      times.push_back(reader.time()[chosen[k]]);
      auto put = [&](size_t at, double q) {
        const auto w = static_cast<std::uint16_t>(std::clamp(std::lround(q), 0L, 65535L));
        bytes[2 * at] = static_cast<char>(w & 0xff);
        bytes[2 * at + 1] = static_cast<char>(w >> 8);
      };
      for (int i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) put(3 * i + a, (x(i, a) - lo(a)) / step(a));
        put(3 * static_cast<size_t>(n) + i, v.row(i).norm() / speedStep);
        put(4 * static_cast<size_t>(n) + i, u.row(i).norm() / controlStep);
      }
      js << (k ? ",\n\"" : "\"") << base64(bytes) << '"';
      if (n >= 2 && n <= kClosestObjects) {
        const Pair p = closestPair(x, model.objectRadius(), lo, hi);
        if (p.a >= 0 && p.value < soFar.value) soFar = p;
      }
      closest.push_back(soFar.a < 0 ? Json() : Json::array({soFar.a, soFar.b, soFar.value}));
    }
    meta["times"] = std::move(times);
    meta["closest"] = std::move(closest);
    meta["closestNote"] =
        n > kClosestObjects ? "not looked for above " + std::to_string(kClosestObjects) + " objects"
                            : "";
    js << "],\n\"meta\": " << meta.dump() << "};\n";
    js.flush();
    if (!js) throw OutputError(data.path().string() + ": cannot be written");
  }
  data.commit();
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(out, ec)) {
    if (e.is_regular_file(ec)) summary.bytes += static_cast<double>(e.file_size(ec));
  }
  return summary;
}

}  // namespace findpath
