// The replay's data as the page reads it: every file beside the page, and the samples of the
// trajectory file quantized to within half the step the data states.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <unistd.h>

#include "findpath/core/data.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/trajectory_file.hpp"
#include "findpath/media/replay.hpp"

using namespace findpath;

namespace {

std::string decode64(const std::string& in) {
  std::string out;
  int bits = 0, value = 0;
  for (char c : in) {
    const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = c ? std::strchr(table, c) : nullptr;
    if (at == nullptr) break;  // '=' ends it
    value = value << 6 | static_cast<int>(at - table);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((value >> bits) & 0xff);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("The replay's data holds positions, speeds and |u| within half their steps, and limits",
          "[media][replay]") {
  const SwarmSpec spec{.count = 6};
  Scenario sc = randomSwarm(spec);
  const bool limited = GENERATE(false, true);
  if (limited) sc.maxSpeed = 50.0, sc.objects[2].maxAcceleration = 7.0;
  const Model m(sc);
  Data d(m, nullptr);
  const int n = m.objectCount(), samples = 9;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("findpath_replay_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto position = [&](int s, int i, int a) { return 10.0 * std::sin(0.3 * s + i + 2.0 * a); };
  // |u| = 0.5 s + i, along y.
  {
    TrajectoryFile file(dir, TrajectoryFormat::Csv, m, 1);
    d.x.resize(n, 3), d.v.resize(n, 3), d.u.resize(n, 3);
    for (int s = 0; s < samples; ++s) {
      d.t = 0.5 * s;
      for (int i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
          d.x(i, a) = position(s, i, a);
          d.v(i, a) = a == 0 ? i : 0.0;
          d.u(i, a) = a == 1 ? -(0.5 * s + i) : 0.0;
        }
      }
      file.observe(d);
    }
    file.finish();
  }
  ReplayLook look;
  look.cameras.push_back(
      {"iso", Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 35.0});
  const ReplaySummary summary = writeReplay(dir, m, look);
  for (const char* f : {"three.min.js", "OrbitControls.js", "replay.js", "data.js"})
    CHECK(std::filesystem::file_size(dir / "replay" / f) > 0);
  CHECK(summary.samples == samples);
  CHECK(summary.written == samples);
  CHECK(summary.subsample.empty());
  std::ifstream in(dir / "replay" / "data.js");
  std::stringstream text;
  text << in.rdbuf();
  const std::string js = text.str(), head = "window.findpathReplayData = ";
  REQUIRE(js.rfind(head, 0) == 0);
  const auto data = nlohmann::json::parse(js.substr(head.size(), js.rfind(';') - head.size()));
  const auto& meta = data["meta"];
  REQUIRE(data["frames"].size() == static_cast<size_t>(samples));
  CHECK(meta["objects"] == n);
  CHECK(meta["cameras"][0]["name"] == "iso");
  if (limited) {
    REQUIRE(meta["maxSpeed"].size() == static_cast<size_t>(n));
    REQUIRE(meta["maxAcceleration"].size() == static_cast<size_t>(n));
    CHECK(meta["maxSpeed"][0] == 50.0);
    CHECK(meta["maxAcceleration"][2] == 7.0);
    CHECK(meta["maxAcceleration"][0].is_null());
  } else {
    CHECK(meta["maxSpeed"].empty());
    CHECK(meta["maxAcceleration"].empty());
  }
  double worst = 0.0, worstSpeed = 0.0, worstControl = 0.0;
  for (int s = 0; s < samples; ++s) {
    CHECK(meta["times"][s].get<double>() == 0.5 * s);
    const std::string bytes = decode64(data["frames"][s].get<std::string>());
    REQUIRE(bytes.size() == 10u * n);
    auto word = [&](int k) {
      return static_cast<unsigned char>(bytes[2 * k]) | static_cast<unsigned char>(bytes[2 * k + 1])
                                                            << 8;
    };
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) {
        const double back =
            meta["lo"][a].get<double>() + word(3 * i + a) * meta["step"][a].get<double>();
        worst = std::max(worst, std::abs(back - position(s, i, a)) / meta["step"][a].get<double>());
      }
      worstSpeed =
          std::max(worstSpeed, std::abs(word(3 * n + i) * meta["speedStep"].get<double>() - i) /
                                   meta["speedStep"].get<double>());
      const double control = meta["controlStep"].get<double>();
      worstControl =
          std::max(worstControl, std::abs(word(4 * n + i) * control - (0.5 * s + i)) / control);
    }
  }
  // Half a step, and a little for the rounding of the step itself.
  CHECK(worst <= 0.5 + 1e-6);
  CHECK(worstSpeed <= 0.5 + 1e-6);
  CHECK(worstControl <= 0.5 + 1e-6);
  // The largest |u|, 0.5 (samples - 1) + n - 1, is the top of the 16 bits.
  CHECK(meta["controlStep"].get<double>() * 65535.0 == Approx(0.5 * (samples - 1) + n - 1));
  CHECK(summary.quantum ==
        Approx(std::max({meta["step"][0].get<double>(), meta["step"][1].get<double>(),
                         meta["step"][2].get<double>()})));
  std::filesystem::remove_all(dir);
}

TEST_CASE("The replay's budget keeps a 10,000-object page within 50 MB and 100,000 within 200",
          "[media][replay]") {
  // The budget is data.js's; three.js (0.9 MB), the script, what data.js says of each object
  // (names, radii, targets, limits: 110 bytes an object in the limited swap's) and the page come
  // on top.
  CHECK(replayBudget(10000) + 1e6 + 110.0 * 10000 + 2e6 < 50e6);
  CHECK(replayBudget(100000) + 1e6 + 110.0 * 100000 + 2e6 < 200e6);
  CHECK(replayBudget(3) == replayBudget(10000));
}

TEST_CASE("The replay keeps as many samples as its budget holds, evenly spread",
          "[media][replay]") {
  // The 10,000-object swap over 60 s at --sample-every 10: 601 written, 300 fit in 40 MB.
  const std::vector<int> kept = replaySamples(601, 10000);
  REQUIRE(kept.size() == 300u);
  CHECK(kept.front() == 0);
  CHECK(kept.back() == 600);
  for (size_t k = 1; k < kept.size(); ++k) {
    INFO("sample " << k);
    CHECK((kept[k] - kept[k - 1] == 2 || kept[k] - kept[k - 1] == 3));
  }
  CHECK(static_cast<double>(kept.size()) * 10000 * 10 * 4 / 3 <= replayBudget(10000));
  // What fits is kept whole: the 100,000 swap over 6 s at --sample-every 5.
  const std::vector<int> all = replaySamples(121, 100000);
  REQUIRE(all.size() == 121u);
  CHECK(all.back() == 120);
}
