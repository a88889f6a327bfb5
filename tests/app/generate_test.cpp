// findpath generate, black box: what the generated scenarios hold and what the command says.
#include <nlohmann/json.hpp>
#include <set>

#include "cli_support.hpp"

using namespace findpath::test;
using nlohmann::json;

namespace {

json generated(const std::filesystem::path& file) {
  return json::parse(readText(file));
}

}  // namespace

TEST_CASE("generate random sends every object to another object's start, never its own",
          "[cli][generate]") {
  // Issue 26: seeds 3, 4 and 5 of 50 objects each sent one object to its own start.
  const auto dir = freshDir("findpath_cli_generate_random");
  for (const char* seed : {"1", "3", "4", "5", "6"}) {
    for (const char* count : {"2", "3", "50"}) {
      const auto file = dir / ("random-" + std::string(count) + "-" + seed + ".json");
      REQUIRE(run("generate random --count " + std::string(count) + " --seed " + seed +
                  " -q --out " + file.string())
                  .code == 0);
      const json sc = generated(file);
      std::set<std::vector<double>> starts, targets;
      for (const auto& o : sc["objects"]) {
        INFO("seed " << seed << ", " << count << " objects, " << o["name"]);
        CHECK(o["position"] != o["target"]["center"]);
        starts.insert(o["position"].get<std::vector<double>>());
        targets.insert(o["target"]["center"].get<std::vector<double>>());
      }
      CHECK(starts == targets);  // each target is another object's start
    }
  }
  CHECK_REFUSED("generate random --count 1 --out " + (dir / "one.json").string(),
                "--count: random sends each object to another object's "
                "start, so it needs at least 2; got 1");
  CHECK_FALSE(std::filesystem::exists(dir / "one.json"));
}

TEST_CASE("generate says sizes as given and counts in good English", "[cli][generate]") {
  const auto dir = freshDir("findpath_cli_generate_words");
  // Issue 26: radii were printed as ints (100.7 said 100; 3e9 said -2147483648).
  const Result r = run("generate sphere-swap --count 5 --sphere-radius 100.7 --out " +
                       (dir / "a.json").string());
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("5 objects on a sphere of radius 100.7,"));
  CHECK_THAT(generated(dir / "a.json")["description"].get<std::string>(),
             Catch::Contains("radius 100.7,"));
  const Result huge =
      run("generate ring-swap --count 5 --sphere-radius 3e9 --out " + (dir / "b.json").string());
  REQUIRE(huge.code == 0);
  CHECK_THAT(huge.out, Catch::Contains("on a circle of radius 3e+09,"));
  CHECK_THAT(generated(dir / "b.json")["description"].get<std::string>(),
             !Catch::Contains("-2147483648"));
  // One object: no plural, and no closest pair (there is none).
  const Result one = run("generate ring-swap --count 1 --out " + (dir / "c.json").string());
  REQUIRE(one.code == 0);
  CHECK_THAT(one.out, Catch::Contains(": 1 object on a circle of radius"));
  CHECK_THAT(one.out, !Catch::Contains("objects"));
  CHECK_THAT(one.out, !Catch::Contains("inf"));
}

TEST_CASE("generate lattice honours --sphere-radius and --object-radius, and says what it wrote",
          "[cli][generate]") {
  const auto dir = freshDir("findpath_cli_generate_lattice");
  REQUIRE(run("generate lattice --count 27 -q --out " + (dir / "default.json").string()).code == 0);
  REQUIRE(run("generate lattice --count 64 --sphere-radius 100 --object-radius 2 -q --out " +
              (dir / "sized.json").string())
              .code == 0);
  const json plain = generated(dir / "default.json"), sized = generated(dir / "sized.json");
  // The interaction range is 8 object radii, as --help says (it was 8 whatever the radius).
  CHECK(plain["interaction_range"] == 12.0);
  CHECK(sized["interaction_range"] == 16.0);
  // --sphere-radius is the lattice's half side: 4 sites a side, spacing 2 x 100 / 4.
  CHECK_THAT(sized["description"].get<std::string>(), Catch::Contains("spacing 50,"));
  const auto first = sized["objects"][0]["position"].get<std::vector<double>>();
  const auto second = sized["objects"][1]["position"].get<std::vector<double>>();
  CHECK(std::abs(second[0] - first[0]) > 45.0);
  // No obstacles written, none described.
  CHECK_FALSE(plain.contains("obstacles"));
  CHECK_THAT(plain["description"].get<std::string>(), !Catch::Contains("obstacle"));
  // Objects too large for the lattice: the advice names the option that helps, which works.
  const Result big = run("generate lattice --count 27 --object-radius 5 --sphere-radius 12 --out " +
                         (dir / "big.json").string());
  CHECK(big.code == 2);
  CHECK_THAT(big.err, Catch::Contains("--sphere-radius: with 27 objects of radius 5"));
  CHECK_THAT(big.err, Catch::Contains("expected a larger --sphere-radius"));
  CHECK(run("generate lattice --count 27 --object-radius 5 --sphere-radius 60 -q --out " +
            (dir / "big.json").string())
            .code == 0);
}

TEST_CASE("generate --out into a folder writes <name>.json there", "[cli][generate]") {
  // Issue 26: "adir/" was taken for a file name ("cannot be replaced: Not a directory").
  const auto dir = freshDir("findpath_cli_generate_folder");
  const Result r = run("generate ring-swap --count 4 --out " + (dir / "adir").string() + "/");
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  CHECK(std::filesystem::is_regular_file(dir / "adir" / "ring-swap-4.json"));
  // An existing folder without the slash is the same.
  const Result again = run("generate ring-swap --count 4 -q --out " + (dir / "adir").string());
  CHECK(again.code == 0);
  CHECK(std::filesystem::is_regular_file(dir / "adir" / "ring-swap-4.json"));
}

TEST_CASE("generate with limits writes a scenario whose vehicles can get home", "[cli][generate]") {
  // A new user's report: --max-speed 2 --max-acceleration 2 kept the unlimited swarms' gains 6
  // and 60 s, where a 200-unit trip takes at least 100 s: 50 of 50 objects not home, exit 3.
  const auto dir = freshDir("findpath_cli_generate_limits");
  const auto file = dir / "s50.json";
  REQUIRE(run("generate sphere-swap --count 50 --max-speed 2 --max-acceleration 2 -q --out " +
              file.string())
              .code == 0);
  const json sc = generated(file);
  CHECK(sc["alpha"] == 0.4);
  CHECK(sc["beta"] == 0.4);
  CHECK(sc["step"] == 0.125);
  CHECK(sc["duration"] == 300.0);  // 3 times 200 / 2, the farthest trip at the top speed
  // The barriers reach a third of the radius (1.5) past the braking paths, not 85% of the
  // targets' closest gap (40.7 here): a longer reach slowed the crowd (generate.cpp).
  CHECK(sc["interaction_range"] == 0.5);
  const Result r = run("simulate " + file.string() + " --no-plots --trajectory none --out " +
                       (dir / "run").string());
  INFO(r.out << r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("all 50 objects arrived"));
  // The acceleration binds: 2 sqrt(200 / 0.5) = 40 s at the least, and never below 60 s.
  REQUIRE(run("generate sphere-swap --count 50 --max-speed 100 --max-acceleration 0.5 -q --out " +
              (dir / "a.json").string())
              .code == 0);
  CHECK(generated(dir / "a.json")["duration"] == 120.0);
  // A ring of 40 small vehicles (radius 0.5 on a ring of 25.5): with the range of 85% of the
  // targets' gap (2.55) all 40 jammed at the centre, safe but never home, and the adaptive steps
  // fell to 3e-6 s; with a third of the radius they come home (35.25 s on 2026-12-24).
  REQUIRE(run("generate ring-swap --count 40 --object-radius 0.5 --max-speed 2 "
              "--max-acceleration 2 -q --out " + (dir / "ring40.json").string())
              .code == 0);
  const Result ring = run("simulate " + (dir / "ring40.json").string() +
                          " --no-plots --trajectory none --out " + (dir / "ring40").string());
  INFO(ring.out << ring.err);
  CHECK(ring.code == 0);
  CHECK_THAT(ring.out, Catch::Contains("all 40 objects arrived"));
  // An acceleration limit without a top speed: nothing would bound the braking distances.
  const Result alone = run("generate sphere-swap --count 50 --max-acceleration 0.5 -q --out " +
                           (dir / "b.json").string());
  CHECK(alone.code == 2);
  CHECK_THAT(alone.err, Catch::Contains("--max-acceleration: a largest acceleration needs a top "
                                        "speed too (--max-speed)"));
  CHECK_FALSE(std::filesystem::exists(dir / "b.json"));
}
