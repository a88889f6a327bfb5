// The renderer on a real off-screen context: colours where objects project, depth, a golden
// image, and the same picture through EGL where it exists.
#include <array>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <thread>

#include "findpath/core/format.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/mesh_file.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/png.hpp"
#include "findpath/platform/context.hpp"
#include "findpath/render/camera.hpp"
#include "findpath/render/renderer.hpp"
#include "findpath/render/scene_builder.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

// One OSMesa context for the whole test program (a context is current on its thread).
GlContext& context() {
  static std::unique_ptr<GlContext> ctx = makeOsMesaContext();
  return *ctx;
}

Renderer::ProcLoader loader(GlContext& ctx) {
  return [&ctx](const char* name) { return ctx.proc(name); };
}

SceneView threeSpheres() {
  SceneView v;
  v.camera.eye = Eigen::Vector3d(0, -30, 8);
  v.camera.target = Eigen::Vector3d(0, 0, 0);
  v.spheres = {{{-6, 0, 0}, 2.0, Rgba(0.9f, 0.1f, 0.1f, 1)},
               {{0, 0, 0}, 2.0, Rgba(0.1f, 0.8f, 0.1f, 1)},
               {{6, 0, 0}, 2.0, Rgba(0.1f, 0.2f, 0.9f, 1)},
               {{0, 8, 0}, 3.0, Rgba(0.9f, 0.5f, 0.1f, 0.3f)}};
  v.lines.push_back({{{-8, -2, -3}, {8, -2, -3}}, Rgba(0.2f, 0.2f, 0.2f, 1), 2.0f});
  v.labels.push_back({{-6, 0, 0}, "A1", Rgba(0.9f, 0.1f, 0.1f, 1), 14, -14});
  v.overlay = {"t = 1.00 s", "gradient controller"};
  return v;
}

int dominantChannel(const std::uint8_t* p) {
  return p[0] > p[1] && p[0] > p[2] ? 0 : (p[1] > p[2] ? 1 : 2);
}

}  // namespace

TEST_CASE("An off-screen render is not blank and each object has its colour where it projects",
          "[render]") {
  Renderer r(loader(context()), 320, 180);
  CHECK_THAT(r.glRenderer(), Catch::Contains("llvmpipe"));
  const SceneView v = threeSpheres();
  r.draw(v);
  const Image& img = r.readBack();
  REQUIRE(img.width == 320);
  REQUIRE(img.rgb.size() == 320u * 180u * 3u);
  int nonWhite = 0;
  for (size_t k = 0; k < img.rgb.size(); k += 3)
    nonWhite += img.rgb[k] < 240 || img.rgb[k + 1] < 240 || img.rgb[k + 2] < 240;
  CHECK(nonWhite > 2000);
  for (int i = 0; i < 3; ++i) {
    double x, y;
    REQUIRE(project(v.camera, 320, 180, v.spheres[i].center, x, y));
    const std::uint8_t* p = img.pixel(static_cast<int>(x), static_cast<int>(y));
    INFO("sphere " << i << " at (" << x << ", " << y << "): " << int(p[0]) << " " << int(p[1])
                   << " " << int(p[2]));
    CHECK(dominantChannel(p) == i);
  }
}

TEST_CASE("A nearer sphere hides a farther one, whatever the order they are listed in",
          "[render][depth]") {
  Renderer r(loader(context()), 160, 90);
  for (bool nearFirst : {true, false}) {
    SceneView v;
    v.camera.eye = Eigen::Vector3d(0, -20, 0);
    v.camera.target = Eigen::Vector3d::Zero();
    const SphereItem nearRed{{0, -5, 0}, 1.5, Rgba(0.9f, 0.1f, 0.1f, 1)};
    const SphereItem farBlue{{0, 5, 0}, 3.0, Rgba(0.1f, 0.1f, 0.9f, 1)};
    v.spheres = nearFirst ? std::vector{nearRed, farBlue} : std::vector{farBlue, nearRed};
    r.draw(v);
    const Image& img = r.readBack();
    CHECK(dominantChannel(img.pixel(80, 45)) == 0);
    // Beside the small red sphere the large blue one still shows.
    CHECK(dominantChannel(img.pixel(80 + 22, 45)) == 2);
  }
}

TEST_CASE(
    "Spheres a few pixels across: opaque ones keep their colour, a translucent one tints "
    "what is behind it and nothing in front, with or without multisampling",
    "[render][impostor]") {
  // 320x180, 40 degrees: at 200 units a sphere of radius 2 is 2.5 pixels, one of radius 4 is
  // 4.9, both drawn as impostors. Beyond 2000 spheres a frame is drawn without multisampling:
  // 2500 more spheres behind the camera take that path and are never seen.
  const SphereItem red{{-30, 0, 0}, 2.0, Rgba(0.9f, 0.1f, 0.1f, 1)};
  const SphereItem hiddenTarget{{-30, 20, 0}, 4.0, Rgba(0.1f, 0.1f, 0.9f, 0.28f)};
  const SphereItem green{{0, 0, 0}, 2.0, Rgba(0.1f, 0.8f, 0.1f, 1)};
  const SphereItem greenTarget{{0, 0, 0}, 4.0, Rgba(0.1f, 0.1f, 0.9f, 0.28f)};
  const SphereItem emptyTarget{{30, 0, 0}, 4.0, Rgba(0.1f, 0.1f, 0.9f, 0.28f)};
  Renderer r(loader(context()), 320, 180);
  auto centre = [&](const SceneView& v, const SphereItem& s) {
    double x, y;
    REQUIRE(project(v.camera, 320, 180, s.center, x, y));
    const std::uint8_t* p = r.readBack().pixel(static_cast<int>(x), static_cast<int>(y));
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  std::array<std::array<int, 3>, 2> redAlone, greenAlone, redHiding, greenInside, empty;
  for (int path = 0; path < 2; ++path) {
    SceneView v;
    v.camera.eye = Eigen::Vector3d(0, -200, 0);
    v.camera.target = Eigen::Vector3d::Zero();
    for (int k = 0; path == 1 && k < 2500; ++k)
      v.spheres.push_back({{k % 50 - 25.0, -400.0, k / 50 - 25.0}, 1.0, Rgba(0, 0, 0, 1)});
    v.spheres.push_back(red);
    v.spheres.push_back(green);
    r.draw(v);
    redAlone[path] = centre(v, red);
    greenAlone[path] = centre(v, green);
    v.spheres.push_back(hiddenTarget);
    v.spheres.push_back(greenTarget);
    v.spheres.push_back(emptyTarget);
    r.draw(v);
    redHiding[path] = centre(v, red);
    greenInside[path] = centre(v, green);
    empty[path] = centre(v, emptyTarget);
    INFO("path " << path << ": red " << redAlone[path][0] << " -> " << redHiding[path][0]
                 << ", green's blue " << greenAlone[path][2] << " -> " << greenInside[path][2]
                 << ", empty target " << empty[path][0] << " " << empty[path][1] << " "
                 << empty[path][2]);
    auto dominant = [](const std::array<int, 3>& p) {
      return p[0] > p[1] && p[0] > p[2] ? 0 : (p[1] > p[2] ? 1 : 2);
    };
    CHECK(dominant(redAlone[path]) == 0);
    CHECK(dominant(greenAlone[path]) == 1);
    // A target behind an opaque sphere leaves its centre as it was.
    for (int c = 0; c < 3; ++c) CHECK(std::abs(redHiding[path][c] - redAlone[path][c]) <= 2);
    // One around a sphere tints it blue and leaves it green.
    CHECK(dominant(greenInside[path]) == 1);
    CHECK(greenInside[path][2] > greenAlone[path][2] + 20);
    // An empty one tints the white background blue.
    CHECK(dominant(empty[path]) == 2);
    CHECK(empty[path][0] < 220);
  }
  // Both paths agree inside the spheres (multisampling only changes their edges).
  for (int c = 0; c < 3; ++c) {
    CHECK(std::abs(redHiding[0][c] - redHiding[1][c]) <= 3);
    CHECK(std::abs(greenInside[0][c] - greenInside[1][c]) <= 3);
    CHECK(std::abs(empty[0][c] - empty[1][c]) <= 3);
  }
}

TEST_CASE(
    "A translucent sphere shows its inner face through its outer one, and under 6 pixels "
    "of radius its outer face only",
    "[render][impostor]") {
  Renderer r(loader(context()), 320, 180);
  auto centreRed = [&](double distance) {
    SceneView v;
    v.camera.eye = Eigen::Vector3d(0, -distance, 0);
    v.camera.target = Eigen::Vector3d::Zero();
    v.spheres = {{{0, 0, 0}, 4.0, Rgba(0.1f, 0.1f, 0.9f, 0.28f)}};
    r.draw(v);
    return int(r.readBack().pixel(160, 90)[0]);
  };
  // On white, one layer of alpha 0.28 leaves red near 255 (1 - 0.28) = 184, two layers near 132.
  const int near = centreRed(60.0), far = centreRed(400.0);  // 16 and 2.5 pixels of radius
  INFO("red at the centre: " << near << " near, " << far << " far");
  CHECK(near < 160);
  CHECK(far > 165);
}

TEST_CASE("A fixed scene matches its golden image", "[render][golden]") {
  Renderer r(loader(context()), 320, 180);
  r.draw(threeSpheres());
  const Image& img = r.readBack();
  const auto golden = test::sourceDir() / "tests" / "render" / "golden" / "three_spheres.png";
  if (std::getenv("FINDPATH_UPDATE_GOLDEN")) writePng(golden, img);
  const Image ref = readPng(golden);
  REQUIRE(ref.width == img.width);
  REQUIRE(ref.height == img.height);
  double sum = 0;
  int off = 0;
  for (size_t k = 0; k < img.rgb.size(); ++k) {
    const int d = std::abs(int(img.rgb[k]) - int(ref.rgb[k]));
    sum += d;
    off += d > 48;
  }
  const double mean = sum / img.rgb.size();
  INFO("mean difference " << mean << ", channels off by more than 48: " << off);
  // llvmpipe is deterministic for one Mesa and LLVM: here the difference is 0. Another version
  // may place an anti-aliased edge or a glyph's hinting a sample apart: that moves edge pixels a
  // lot and the mean little. So: a mean below 1 level in 255, and under 0.5% of the channels
  // (about 860 of 172 800) off by more than 48.
  CHECK(mean < 1.0);
  CHECK(off < static_cast<int>(img.rgb.size() / 200));
}

TEST_CASE("The scene builder frames a run and follows its objects", "[render][scene]") {
  const Scenario sc = loadScenario(test::scenarioPath("example2"));
  const Model m(sc);
  const Trajectory tr = runRk4(m, {10});
  const Report rep = analyse(m, tr);
  const SceneBuilder scene(m, tr, rep, nullptr, sc.views, {});
  for (const std::string& name : scene.cameraNames()) {
    const CameraView cam = scene.camera(name, 5.0);
    // Every object's start projects inside the image.
    for (int i = 0; i < m.objectCount(); ++i) {
      double x, y;
      REQUIRE(project(cam, 1280, 720, m.initialState().position.row(i).transpose(), x, y));
      INFO(name << ": object " << i << " at " << x << ", " << y);
      CHECK(x > 0);
      CHECK(x < 1280);
      CHECK(y > 0);
      CHECK(y < 720);
    }
  }
  CHECK_THROWS_WITH(scene.camera("fisheye"),
                    Catch::Contains("expected one of: iso, top, front, side, orbit"));
  const SceneView v = scene.frame(0.0, scene.camera("iso"));
  // 3 objects and 5 fixed antitargets, each a sphere; the objects where the run starts.
  CHECK(v.spheres.size() == 8);
  CHECK((v.spheres[5].center - m.initialState().position.row(0).transpose()).norm() < 1e-12);
  CHECK(v.overlay.front() == "t = 0.00 s");
}

TEST_CASE("EGL surfaceless draws the same picture as OSMesa, where it exists", "[render][egl]") {
  // EGL needs its own thread: OSMesa's context is current on this one.
  Image eglImage;
  std::string why;
  std::thread([&] {
    try {
      auto egl = makeEglContext();
      Renderer r(loader(*egl), 320, 180);
      r.draw(threeSpheres());
      eglImage = r.readBack();
    } catch (const ContextError& e) {
      why = e.what();
    }
  }).join();
  if (!why.empty()) {
    WARN("no EGL here, not compared: " << why);
    return;
  }
  Renderer r(loader(context()), 320, 180);
  r.draw(threeSpheres());
  const Image& ref = r.readBack();
  double sum = 0;
  for (size_t k = 0; k < ref.rgb.size(); ++k)
    sum += std::abs(int(ref.rgb[k]) - int(eglImage.rgb[k]));
  CHECK(sum / ref.rgb.size() < 1.0);
}

TEST_CASE("A mesh appears where its transform puts it", "[render][mesh]") {
  const MeshData pillar = loadMesh(test::sourceDir() / "assets" / "meshes" / "pillar.obj");
  Renderer r(loader(context()), 320, 180);
  const MeshHandle handle = r.createMesh(pillar);
  for (const Eigen::Vector3d& at : {Eigen::Vector3d(-8, 0, -4), Eigen::Vector3d(8, 0, -4)}) {
    SceneView v;
    v.camera.eye = Eigen::Vector3d(0, -40, 0);
    v.camera.target = Eigen::Vector3d::Zero();
    Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
    t.topLeftCorner<3, 3>() = Eigen::Vector3d(2, 2, 8).asDiagonal();
    t.topRightCorner<3, 1>() = at;
    v.meshes.push_back({handle, t, Rgba(0.1f, 0.2f, 0.9f, 1)});
    r.draw(v);
    const Image& img = r.readBack();
    double x, y, xo, yo;
    REQUIRE(project(v.camera, 320, 180, at + Eigen::Vector3d(0, 0, 4), x, y));
    REQUIRE(project(v.camera, 320, 180, -at + Eigen::Vector3d(0, 0, 4), xo, yo));
    INFO("pillar at x = " << at(0));
    CHECK(dominantChannel(img.pixel(static_cast<int>(x), static_cast<int>(y))) == 2);
    // Where the other position projects, the background shows.
    const std::uint8_t* bg = img.pixel(static_cast<int>(xo), static_cast<int>(yo));
    CHECK(bg[0] + bg[1] + bg[2] > 700);
  }
}

TEST_CASE("A mesh is drawn by its handle: a new mesh of the same size is never the old one",
          "[render][mesh]") {
  // Two meshes with the same vertex and triangle counts, 16 apart: the cache keyed by address and
  // counts would draw the first where the second was asked for.
  const MeshData pillar = loadMesh(test::sourceDir() / "assets" / "meshes" / "pillar.obj")
                              .transformed({-8, 0, -4}, {0, 0, 0}, {2, 2, 8});
  Renderer r(loader(context()), 320, 180);
  SceneView v;
  v.camera.eye = Eigen::Vector3d(0, -40, 0);
  v.camera.target = Eigen::Vector3d::Zero();
  double left, right, y;
  REQUIRE(project(v.camera, 320, 180, {-8, 0, 0}, left, y));
  REQUIRE(project(v.camera, 320, 180, {8, 0, 0}, right, y));
  auto blueAt = [&](double x) {
    const std::uint8_t* p = r.readBack().pixel(static_cast<int>(x), static_cast<int>(y));
    return p[2] > p[0] + 60 && p[2] > p[1] + 60;  // the white background is not blue
  };
  MeshHandle first = r.createMesh(pillar);
  v.meshes = {{first, Eigen::Matrix4d::Identity(), Rgba(0.1f, 0.2f, 0.9f, 1)}};
  r.draw(v);
  CHECK(blueAt(left));
  CHECK_FALSE(blueAt(right));
  r.destroyMesh(first);
  r.draw(v);
  CHECK_FALSE(blueAt(left));  // a destroyed handle draws nothing
  const MeshData moved = pillar.transformed({16, 0, 0}, {0, 0, 0}, {1, 1, 1});
  REQUIRE(moved.vertices.rows() == pillar.vertices.rows());
  const MeshHandle second = r.createMesh(moved);
  CHECK(second.id != first.id);
  v.meshes = {{second, Eigen::Matrix4d::Identity(), Rgba(0.1f, 0.2f, 0.9f, 1)}};
  r.draw(v);
  CHECK(blueAt(right));
  CHECK_FALSE(blueAt(left));
}

TEST_CASE("Text beyond ASCII is drawn, a letter the font lacks as a mark, never dropped",
          "[render][text]") {
  Renderer r(loader(context()), 320, 180);
  auto ink = [&](const std::string& text) {
    SceneView v;
    v.overlay = {text};
    r.draw(v);
    const Image& img = r.readBack();
    int dark = 0;
    for (int y = 0; y < 60; ++y) {
      for (int x = 0; x < 320; ++x) dark += img.pixel(x, y)[0] < 128;
    }
    return dark;
  };
  const int empty = ink(""), latin = ink("A"), greek = ink("\u03a9"), cjk = ink("\u63a2");
  INFO("ink: empty " << empty << ", A " << latin << ", Omega " << greek << ", CJK " << cjk);
  CHECK(latin > empty);
  CHECK(greek > empty);
  CHECK(cjk > empty);  // the replacement mark
  CHECK(lettersMissing("A1 \u03a9 \u00e9") == "");
  CHECK(lettersMissing("x\u63a2y\u6d4b\u63a2") == "\u63a2\u6d4b");
}

namespace {

// A swap of 100 objects over 30 s: a crowd, some of it home by the end.
struct Crowd {
  Crowd() : model(scenario()), tr(runRk4(model, {1})), rep(analyse(model, tr)) {}
  static Scenario scenario() {
    const SwarmSpec spec{.count = 100};
    Scenario sc = sphereSwap(spec);
    sc.duration = 30.0;
    return sc;
  }
  Model model;
  Trajectory tr;
  Report rep;
};

const Crowd& crowd() {
  static const Crowd c;
  return c;
}

// The mean squared distance of the objects to their centroid at sample s.
double spread(const Trajectory& tr, int s) {
  const auto x = tr.position(s);
  return (x.rowwise() - x.colwise().mean()).squaredNorm() / x.rows();
}

}  // namespace

TEST_CASE(
    "A crowd's frame: spheres coloured by progress, short fading tails, no grid, names or "
    "targets, a colour bar and a scale",
    "[render][scene][crowd]") {
  CHECK(isCrowd(kFewObjects + 1));
  CHECK_FALSE(isCrowd(kFewObjects));
  const Crowd& c = crowd();
  const SceneBuilder scene(c.model, c.tr, c.rep, nullptr, {}, {});
  const CameraView cam = scene.camera("iso");
  const SceneView start = scene.frame(0.0, cam);
  // One sphere per object: no targets, and no grid, tick labels or tails yet.
  CHECK(start.spheres.size() == 100);
  CHECK(start.lines.empty());
  CHECK(start.labels.empty());
  for (const SphereItem& s : start.spheres)
    CHECK((s.colour - SceneBuilder::progressColour(0.0)).norm() < 1e-6);
  CHECK(start.colourBar.colours.size() > 10);
  CHECK(start.scaleBar > 0);
  const SceneView later = scene.frame(c.model.duration(), cam);
  REQUIRE(later.lines.size() == 100);
  int home = 0;
  for (int i = 0; i < 100; ++i) {
    const LineItem& tail = later.lines[i];
    CHECK(tail.fade);
    CHECK(tail.points.size() >= 2);
    CHECK(tail.points.size() <= 9);
    // A tail ends at its object and covers the last 1/25 of the run at most.
    CHECK((tail.points.back().cast<double>() - later.spheres[i].center).norm() < 1e-4);
    const double inTarget =
        (later.spheres[i].center - c.model.targetCenter().row(i).transpose()).norm() <=
        c.model.targetRadius()(i);
    home += inTarget;
    if (inTarget)
      CHECK((later.spheres[i].colour - SceneBuilder::progressColour(1.0)).norm() < 1e-6);
  }
  INFO(home << " of 100 home at the end");
  CHECK(home > 0);
  CHECK(later.overlay.back() == std::to_string(home) + " of 100 objects in their targets");
}

TEST_CASE("A crowd's cameras frame where its objects go, so that they fill most of the frame",
          "[render][scene][crowd]") {
  const Crowd& c = crowd();
  const SceneBuilder scene(c.model, c.tr, c.rep, nullptr, {}, {});
  for (const char* name : {"iso", "top", "front", "side"}) {
    const CameraView cam = scene.camera(name);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (int s = 0; s < c.tr.samples(); s += 50) {
      for (int i = 0; i < 100; ++i) {
        double x, y;
        REQUIRE(project(cam, 1280, 720, c.tr.position(s).row(i).transpose(), x, y));
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
    INFO(name << ": x " << x0 << " to " << x1 << ", y " << y0 << " to " << y1);
    CHECK(x0 > 0);
    CHECK(x1 < 1280);
    CHECK(y0 > 0);
    CHECK(y1 < 720);
    // The grid's box framed before left the sphere of objects about 40% of the frame's height.
    CHECK(std::max((x1 - x0) / 1280, (y1 - y0) / 720) > 0.7);
  }
}

TEST_CASE(
    "A crowd's poster: the crowd when closest together, and the whole paths of the last to "
    "arrive and of objects that started far from it",
    "[render][scene][crowd]") {
  const Crowd& c = crowd();
  const SceneBuilder scene(c.model, c.tr, c.rep, nullptr, {}, {});
  const double t = scene.posterTime();
  int at = 0;
  while (c.tr.time[at] < t) ++at;
  for (int s = 0; s < c.tr.samples(); s += 7) CHECK(spread(c.tr, at) <= spread(c.tr, s));
  const std::vector<int> paths = scene.posterPaths();
  REQUIRE(paths.size() == 4);
  CHECK(std::set<int>(paths.begin(), paths.end()).size() == 4);
  for (int i = 0; i < 100; ++i) {
    const ObjectResult& o = c.rep.objects[i];
    const ObjectResult& first = c.rep.objects[paths[0]];
    if (o.timeToTarget && first.timeToTarget) CHECK(*o.timeToTarget <= *first.timeToTarget);
    if (!first.timeToTarget) CHECK(o.finalDistanceToTarget <= first.finalDistanceToTarget);
  }
  const SceneView v = scene.poster(scene.camera("iso"));
  std::vector<const LineItem*> whole;
  for (const LineItem& l : v.lines) {
    if (l.onTop) whole.push_back(&l);
  }
  REQUIRE(whole.size() == 4);
  for (size_t k = 0; k < 4; ++k) {
    const int i = paths[k];
    CHECK((whole[k]->points.front().cast<double>() - c.tr.position(0).row(i).transpose()).norm() <
          1e-4);
    CHECK((whole[k]->points.back().cast<double>() -
           c.tr.position(c.tr.samples() - 1).row(i).transpose())
              .norm() < 1e-4);
    CHECK((whole[k]->colour - SceneBuilder::highlightColour(static_cast<int>(k))).norm() < 1e-6);
  }
  REQUIRE(v.labels.size() == 4);
  for (const LabelItem& l : v.labels) CHECK(l.boxed);
  // The crowd where posterTime says, the four in their own colours.
  CHECK((v.spheres[paths[0]].colour - SceneBuilder::highlightColour(0)).norm() < 1e-6);
  CHECK_THAT(v.overlay[1], Catch::Contains("when closest together"));
  CHECK_THAT(v.overlay[2], Catch::Contains(c.model.objectName(paths[0])));
}

TEST_CASE("A highlighted object's path so far is drawn bold and named, in a crowd and not",
          "[render][scene]") {
  const Crowd& c = crowd();
  SceneStyle style;
  style.highlight = {7};
  const SceneBuilder scene(c.model, c.tr, c.rep, nullptr, {}, style);
  const SceneView v = scene.frame(10.0, scene.camera("iso"));
  const auto path =
      std::find_if(v.lines.begin(), v.lines.end(), [](const LineItem& l) { return l.onTop; });
  REQUIRE(path != v.lines.end());
  CHECK((path->points.front().cast<double>() - c.tr.position(0).row(7).transpose()).norm() < 1e-4);
  CHECK((path->points.back().cast<double>() - v.spheres[7].center).norm() < 1e-4);
  CHECK((v.spheres[7].colour - SceneBuilder::highlightColour(0)).norm() < 1e-6);
  REQUIRE(v.labels.size() == 1);
  CHECK(v.labels[0].text == "A8");
  // Example 1 keeps its colours and labels; the pick's trail is drawn wider over its own.
  const Scenario sc = loadScenario(test::scenarioPath("example1"));
  const Model m(sc);
  const Trajectory tr = runRk4(m, {10});
  const Report rep = analyse(m, tr);
  SceneStyle one;
  one.highlight = {1};
  const SceneView plain = SceneBuilder(m, tr, rep, nullptr, sc.views, {}).frame(5.0, {});
  const SceneView picked = SceneBuilder(m, tr, rep, nullptr, sc.views, one).frame(5.0, {});
  CHECK(picked.lines.size() == plain.lines.size() + 1);
  CHECK(picked.lines.back().width > plain.lines.back().width);
  CHECK((picked.lines.back().colour - SceneBuilder::objectColour(1)).norm() < 1e-6);
  CHECK(picked.labels.size() == plain.labels.size());
}

TEST_CASE(
    "A fading line fades out toward its start, a line on top shows through a sphere, and the "
    "colour bar shows its colours",
    "[render][crowd]") {
  Renderer r(loader(context()), 320, 180);
  SceneView v;
  v.camera.eye = Eigen::Vector3d(0, -40, 0);
  v.camera.target = Eigen::Vector3d::Zero();
  v.lines.push_back({{{-10, 0, 5}, {10, 0, 5}}, Rgba(0.9f, 0.1f, 0.1f, 1), 6.0f, true});
  v.spheres.push_back({{0, -10, -5}, 3.0, Rgba(0.1f, 0.1f, 0.9f, 1)});
  LineItem behind{{{-10, 0, -5}, {10, 0, -5}}, Rgba(0.1f, 0.8f, 0.1f, 1), 6.0f};
  v.lines.push_back(behind);
  v.colourBar.title = "bar";
  v.colourBar.colours = {Rgba(0.9f, 0.1f, 0.1f, 1), Rgba(0.1f, 0.1f, 0.9f, 1)};
  auto at = [&](const Eigen::Vector3d& p) {
    double x, y;
    REQUIRE(project(v.camera, 320, 180, p, x, y));
    const std::uint8_t* q = r.readBack().pixel(static_cast<int>(x), static_cast<int>(y));
    return std::array<std::uint8_t, 3>{q[0], q[1], q[2]};
  };
  r.draw(v);
  const auto tail = at({-9, 0, 5}), head = at({9, 0, 5});
  INFO("tail " << int(tail[0]) << " " << int(tail[1]) << " " << int(tail[2]) << ", head "
               << int(head[0]) << " " << int(head[1]) << " " << int(head[2]));
  CHECK(tail[1] > 200);                                // nearly the white background
  CHECK(head[1] < 140);                                // red
  CHECK(dominantChannel(at({0, 0, -5}).data()) == 2);  // the sphere hides the green line
  v.lines[1].onTop = true;
  r.draw(v);
  CHECK(dominantChannel(at({0, 0, -5}).data()) == 1);  // which now shows over it
  // The bar's two steps, red then blue, in the bottom-left corner (27 x 3 pixels each here).
  int red = 0, blue = 0;
  for (int x = 0; x < 160; ++x) {
    for (int y = 120; y < 180; ++y) {
      const std::uint8_t* q = r.readBack().pixel(x, y);
      red += q[0] > 180 && q[1] < 80 && q[2] < 80;
      blue += q[2] > 180 && q[0] < 80 && q[1] < 80;
    }
  }
  CHECK(red > 40);
  CHECK(blue > 40);
}

TEST_CASE("A name too long is shortened where it is drawn, one the font cannot draw is its field",
          "[render][scene][text]") {
  Scenario sc = loadScenario(test::scenarioPath("example2"));
  sc.name = "example2-with-a-name-far-longer-than-a-label-should-be";
  sc.objects[0].name = "A1-" + std::string(60, 'x') + "-end";
  sc.objects[1].name = "\u63a2\u6d4b1";
  sc.obstacles[0].name = "\U0001f680";
  const Model m(sc);
  const Trajectory tr = runRk4(m, {10});
  const Report rep = analyse(m, tr);
  SceneStyle all;
  all.names = Labels::All;
  const SceneBuilder scene(m, tr, rep, nullptr, sc.views, all);
  const SceneView v = scene.frame(5.0, scene.camera("iso"));
  std::vector<std::string> texts;
  for (const LabelItem& l : v.labels) texts.push_back(l.text);
  CHECK(std::find(texts.begin(), texts.end(), shortenText(sc.objects[0].name, kLabelColumns)) !=
        texts.end());
  CHECK(std::find(texts.begin(), texts.end(), "objects[1]") != texts.end());
  CHECK(std::find(texts.begin(), texts.end(), "obstacles[0]") != texts.end());
  for (const std::string& t : texts) {
    INFO(t);
    CHECK(textColumns(t) <= kLabelColumns);
    CHECK(lettersMissing(t).empty());
  }
  CHECK_THAT(scene.poster(scene.camera("iso")).overlay.front(),
             Catch::StartsWith(shortenText(sc.name, kLabelColumns) + ":"));
  CHECK(scene.namesReplaced() ==
        std::vector<std::string>{"\"\u63a2\u6d4b1\" (objects[1].name) as objects[1]",
                                 "\"\U0001f680\" (obstacles[0].name) as obstacles[0]"});
}
