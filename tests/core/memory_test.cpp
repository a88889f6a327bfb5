// Estimates of what a run holds in memory, and the refusals built on them.
#include <catch2/catch.hpp>

#include "findpath/core/format.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/mesh_file.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;

TEST_CASE("The cover bound is at least the cover, and close to it", "[memory][cover]") {
  for (const char* name : {"pillar", "wall_window"}) {
    const MeshData mesh =
        loadMesh(test::sourceDir() / "assets" / "meshes" / (std::string(name) + ".obj"))
            .transformed({0, 0, 0}, {0, 0, 0}, {30, 10, 30});
    for (double r : {5.0, 1.5, 0.7}) {
      const double bound = coverSphereBound(mesh, r);
      const double actual = static_cast<double>(sphereCover(mesh, r).size());
      INFO(name << " at " << r << ": bound " << bound << ", cover " << actual);
      CHECK(bound >= actual);
      // Only nested spheres are dropped; on these meshes few are.
      CHECK(bound < 2.0 * actual);
    }
  }
}

TEST_CASE("A trajectory's bytes are its samples times 9 doubles an object", "[memory]") {
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  const Model m(sc);
  const Trajectory tr = runRk4(m);
  // The estimate is an upper bound of what runRk4 keeps, by one sample at most.
  CHECK(trajectorySamples(m, 1) >= tr.samples());
  CHECK(trajectorySamples(m, 1) <= tr.samples() + 1);
  CHECK(trajectoryBytes(m, 1) == trajectorySamples(m, 1) * (1 + 9 * 3) * 8.0);
  CHECK(trajectorySamples(m, 10) < trajectorySamples(m, 1) / 9);
}

TEST_CASE("A run too large is refused with the estimate and what it needs", "[memory]") {
  const Model m(loadScenario(test::scenarioPath("example1")));
  const double bytes = trajectoryBytes(m, 1);
  CHECK_NOTHROW(requireTrajectoryMemory(m, 1, 1, 10 * bytes));
  CHECK_NOTHROW(requireTrajectoryMemory(m, 1, 1, 0.0));  // nothing known: nothing refused
  CHECK_THROWS_AS(requireTrajectoryMemory(m, 1, 2, 2 * bytes), MemoryError);
  std::string msg;
  try {
    requireTrajectoryMemory(m, 1, 1, bytes / 4);
  } catch (const MemoryError& e) {
    msg = e.what();
    CHECK(e.field() == "duration");
    CHECK(e.need() == bytes);
    CHECK(e.available() == bytes / 4);
    CHECK(e.inFile("x.json").what() == "x.json: " + msg);
  }
  INFO(msg);
  // 4002 samples of 1 + 9 * 3 doubles: 896 448 bytes.
  CHECK(msg ==
        "duration: keeping 4002 samples of 3 objects needs about 875 KiB, and findpath uses at "
        "most 80% of the 219 KiB this machine has available; expected a shorter duration or a "
        "larger step");
  // Fewer samples fit.
  CHECK_NOTHROW(requireTrajectoryMemory(m, 8, 1, bytes / 4));
}

TEST_CASE("Bytes are shown in binary units", "[memory]") {
  CHECK(formatBytes(12) == "12 bytes");
  CHECK(formatBytes(1536) == "1.5 KiB");
  CHECK(formatBytes(300.0 * 1024 * 1024) == "300 MiB");
  CHECK(formatBytes(3.0 * 1024 * 1024 * 1024 * 1024) == "3.0 TiB");
}

TEST_CASE("A mesh cover too fine for memory is refused before it is built", "[memory][cover]") {
  Scenario sc = loadScenario(test::scenarioPath("window"));
  sc.obstacles[0].coverRadius = 0.1;
  std::string msg;
  try {
    Model m(sc, 64.0 * 1024 * 1024);
  } catch (const MemoryError& e) {
    msg = e.what();
    CHECK(e.field() == "obstacles[0].cover_radius");
    CHECK(e.need() > 0.8 * e.available());
  }
  INFO(msg);
  CHECK_THAT(msg, Catch::Contains("64 MiB this machine has available"));
  CHECK_THAT(msg, Catch::Contains("expected a larger cover_radius ("));
}
