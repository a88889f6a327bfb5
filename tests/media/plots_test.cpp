// The figures of a run: real PNGs of the size asked, with something drawn, and scripts that
// gnuplot runs again.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "findpath/core/format.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/run_plots.hpp"
#include "support.hpp"

using namespace findpath;

TEST_CASE("Every plot of a run is a PNG of its size with lines on it", "[media][plots]") {
  const Model m(loadScenario(test::scenarioPath("example2")));
  const Trajectory tr = runRk4(m, {5});
  const Report rep = analyse(m, tr);
  const auto dir = std::filesystem::temp_directory_path() / "findpath_plots_test";
  std::filesystem::remove_all(dir);
  const auto specs = runPlots(m, rep, nullptr);
  const auto files = writeRunPlots(dir, m, rep, nullptr);
  REQUIRE(files.size() == 4);
  for (size_t k = 0; k < files.size(); ++k) {
    INFO(files[k].string());
    const Image img = readPng(files[k]);
    CHECK(img.width == specs[k].width);
    CHECK(img.height == specs[k].height);
    // Axes, lines and text: far more than a blank page.
    int ink = 0;
    for (size_t p = 0; p < img.rgb.size(); p += 3)
      ink += img.rgb[p] + img.rgb[p + 1] + img.rgb[p + 2] < 600;
    CHECK(ink > img.width * img.height / 100);
    CHECK(std::filesystem::exists(dir / (specs[k].name + ".dat")));
    CHECK(std::filesystem::exists(dir / (specs[k].name + ".gp")));
  }
  // A user restyles by running the script again: it reproduces the figure.
  std::filesystem::remove(dir / "distance.png");
  CHECK(std::system(("cd '" + dir.string() + "' && gnuplot distance.gp").c_str()) == 0);
  CHECK(readPng(dir / "distance.png").width == 1000);
  std::filesystem::remove_all(dir);
}

TEST_CASE("The plots say what they show", "[media][plots]") {
  const Model m(loadScenario(test::scenarioPath("example1")));
  const Trajectory tr = runRk4(m, {20});
  const Report rep = analyse(m, tr);
  Validation val;
  val.contacts.push_back({"A2", "A3", 1.9, 2.1, 1.2, Eigen::Vector3d::Zero()});
  const auto specs = runPlots(m, rep, &val);
  REQUIRE(specs.size() == 4);
  CHECK(specs[0].name == "controls");
  CHECK(specs[0].panels.size() == 3);
  CHECK(specs[0].panels[0].series.size() == 3);  // one line per object
  CHECK(specs[1].panels[0].logY);                // L(t) on a log axis
  CHECK(specs[1].panels[1].series.size() == 2);  // dL/dt beside the certificate
  CHECK(specs[2].panels.size() == 2);            // point and solid
  CHECK(specs[2].panels[1].spans.size() == 1);   // the contact, shaded
  CHECK(specs[2].panels[1].hlines.front().first == 0.0);
  CHECK(specs[3].panels[0].hlines.front().first == 5.0);  // the target radius
  // Along the gradient controller the estimate follows the certificate (compared at the same
  // times: each series keeps its own peaks).
  const PlotSeries& est = specs[1].panels[1].series[0];
  const PlotSeries& cert = specs[1].panels[1].series[1];
  REQUIRE(est.x.size() > 100);
  double worst = 0, scale = 0;
  for (size_t k = 0; k < est.x.size(); ++k) {
    const size_t j = std::lower_bound(cert.x.begin(), cert.x.end(), est.x[k]) - cert.x.begin();
    if (j >= cert.x.size() || cert.x[j] != est.x[k]) continue;
    worst = std::max(worst, std::abs(est.y[k] - cert.y[j]));
    scale = std::max(scale, std::abs(cert.y[j]));
  }
  CHECK(scale > 0.0);
  CHECK(worst < 0.05 * scale);
}

TEST_CASE("A long name is shortened in the legends, the report keeps it whole", "[media][plots]") {
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  sc.objects[0].name = "A1-" + std::string(60, 'x') + "-end";
  const Model m(sc);
  const Trajectory tr = runRk4(m, {20});
  const Report rep = analyse(m, tr);
  const auto specs = runPlots(m, rep, nullptr);
  for (const PlotSpec* spec : {&specs[0], &specs[3]}) {
    INFO(spec->name);
    const std::string& legend = spec->panels[0].series[0].title;
    CHECK(textColumns(legend) <= 28);
    CHECK_THAT(legend, Catch::StartsWith("A1-xxx") && Catch::EndsWith("-end"));
  }
  CHECK(m.objectName(0) == sc.objects[0].name);
}
