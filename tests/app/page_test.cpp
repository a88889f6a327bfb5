// The report page in a real browser: headless Chromium loads it and its media.

#include "cli_support.hpp"

using namespace findpath::test;

namespace {

// What the page's own check found in headless Chromium ("images 4/4; video none").
std::string pageMedia(const std::filesystem::path& page) {
  const auto profile =
      std::filesystem::temp_directory_path() / ("findpath_chromium_" + std::to_string(getpid()));
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--user-data-dir='" +
      profile.string() + "' --virtual-time-budget=5000 --dump-dom 'file://" + page.string() +
      "' 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string dom;
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, p)) > 0) dom.append(buf, got);
  pclose(p);
  std::filesystem::remove_all(profile);
  const size_t at = dom.find("data-media=\"");
  if (at == std::string::npos) return "no check ran";
  return dom.substr(at + 12, dom.find('"', at + 12) - at - 12);
}

}  // namespace

TEST_CASE("The report page loads in Chromium with its plots, poster and video", "[cli][page]") {
  const auto dir = madeDir("findpath_cli_page");
  REQUIRE(run("validate assets/scenarios/example2.json -q --out " + (dir / "v").string()).code ==
          0);
  CHECK(pageMedia(dir / "v" / "index.html") == "images 4/4; video none");
  REQUIRE(run("render " + shortScenario("example1", "2", dir).string() +
              " -q --width 320 --height 180 --fps 10 --out " + (dir / "r").string())
              .code == 3);  // 2 s: nobody arrives
  CHECK(pageMedia(dir / "r" / "index.html") == "images 5/5; video ok");
  // A page whose video went missing says so.
  std::filesystem::remove(dir / "r" / "example1.mp4");
  CHECK(pageMedia(dir / "r" / "index.html") == "images 5/5; video error");
}
