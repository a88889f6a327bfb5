// The trajectory as it is streamed to its file, past the windows in which its bytes are sent on
// their way to the disk and dropped from the page cache.
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "findpath/core/data.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/trajectory_file.hpp"
#include "findpath/io/trajectory_reader.hpp"

using namespace findpath;

namespace {

// `samples` samples written to DIR as a run would stream them: sample s at t = dt * s, field f
// of object i (x, y, z, then v, then u) value(s, i, f).
template <class Value>
void writeSamples(const std::filesystem::path& dir, TrajectoryFormat format, const Model& m,
                  int samples, double dt, Value value) {
  Data d(m, nullptr);
  const int n = m.objectCount();
  TrajectoryFile file(dir, format, m, 1);
  d.x.resize(n, 3), d.v.resize(n, 3), d.u.resize(n, 3);
  for (int s = 0; s < samples; ++s) {
    d.t = dt * s;
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) {
        d.x(i, a) = value(s, i, a);
        d.v(i, a) = value(s, i, 3 + a);
        d.u(i, a) = value(s, i, 6 + a);
      }
    }
    file.observe(d);
  }
  file.finish();
}

}  // namespace

TEST_CASE("A .npy trajectory of many windows reads back whole", "[io][trajectory]") {
  // 3,000 objects: 216,000 bytes a sample, 400 samples: 86 MB of .npy, windows of 32 MB.
  const SwarmSpec spec{.count = 3000};
  const Model m(randomSwarm(spec));
  const int n = m.objectCount(), samples = 400;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("findpath_trajectory_windows_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // Sample s, object i, field f: a value that names all three.
  auto value = [&](int s, int i, int f) { return s * 1e6 + i * 10.0 + f + 0.25; };
  writeSamples(dir, TrajectoryFormat::Npy, m, samples, 0.5, value);
  const auto path = dir / "trajectory.npy";
  REQUIRE(std::filesystem::file_size(path) == 128 + 9ull * sizeof(double) * n * samples);
  std::ifstream in(path, std::ios::binary);
  in.seekg(128);
  std::vector<double> row(9 * static_cast<size_t>(n));
  long long wrong = 0;
  for (int s = 0; s < samples; ++s) {
    in.read(reinterpret_cast<char*>(row.data()), static_cast<std::streamsize>(row.size() * 8));
    REQUIRE(in.good());
    for (int i = 0; i < n; ++i) {
      for (int f = 0; f < 9; ++f) wrong += row[9 * static_cast<size_t>(i) + f] != value(s, i, f);
    }
  }
  CHECK(wrong == 0);
  std::ifstream times(dir / "time.npy", std::ios::binary);
  times.seekg(128);
  std::vector<double> t(samples);
  times.read(reinterpret_cast<char*>(t.data()), samples * 8);
  REQUIRE(times.good());
  CHECK(t.back() == 0.5 * (samples - 1));
  std::filesystem::remove_all(dir);
}

TEST_CASE("TrajectoryReader reads back what TrajectoryFile wrote, in CSV and in .npy",
          "[io][trajectory]") {
  const SwarmSpec spec{.count = 7};
  const Model m(randomSwarm(spec));
  const int n = m.objectCount(), samples = 5;
  auto value = [&](int s, int i, int f) { return s * 100.0 + i + f / 16.0 + 1.0 / 3.0; };
  for (TrajectoryFormat format : {TrajectoryFormat::Csv, TrajectoryFormat::Npy}) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("findpath_trajectory_reader_" + std::string(toString(format)) + "_" +
                      std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    writeSamples(dir, format, m, samples, 0.25, value);
    TrajectoryReader reader(dir, n);
    REQUIRE(reader.samples() == samples);
    Points x, v, u;
    long long wrong = 0;
    // Out of order, as the replay's two passes read them.
    for (int s : {4, 0, 2, 3, 1}) {
      reader.read(s, x, v, u);
      wrong += reader.time()[s] != 0.25 * s;
      for (int i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
          wrong += x(i, a) != value(s, i, a) || v(i, a) != value(s, i, 3 + a) ||
                   u(i, a) != value(s, i, 6 + a);
        }
      }
    }
    CHECK(wrong == 0);
    std::filesystem::remove_all(dir);
  }
  // No trajectory: the error names the file.
  CHECK_THROWS_WITH(TrajectoryReader(std::filesystem::temp_directory_path() / "findpath_none", 3),
                    Catch::Contains("trajectory.csv: cannot be read"));
}
