// The README's own commands, run as a reader would type them, so that they cannot rot: every
// findpath command line of its shell code blocks runs, and where the block shows what it
// prints (a "$ " transcript), every line shown must come out, in order (wall times, rates and
// the OpenGL driver's name aside). Not run, and said so as a warning: the Slurm submission
// (assets/cluster/sweep.sbatch, which tests/cluster/slurm_sweep.sh submits to a real cluster),
// and the simulation of 10,000 objects (half a minute, a 4.3 GB trajectory); the render commands
// only where the OpenGL tests are built. Lines that do not run findpath (cmake, squeue, xdg-open,
// which needs a display) are the reader's.
#include <algorithm>
#include <cctype>
#include <set>

#include "cli_support.hpp"

using namespace findpath::test;

namespace {

struct Command {
  std::string line;                // as the README writes it, "$ " dropped
  std::vector<std::string> shown;  // the output the README shows after it (transcripts only)
  bool transcript = false;
  int readmeLine = 0;
};

// The shell commands of the README's code blocks (plain or ```sh) that run findpath.
std::vector<Command> readmeCommands() {
  std::istringstream in(readText(sourceDir() / "README.md"));
  std::vector<Command> out;
  std::string line, language;
  bool inBlock = false;
  std::vector<std::string> block;
  std::vector<int> numbers;
  int number = 0;
  auto finish = [&] {
    const bool transcript = std::any_of(block.begin(), block.end(),
                                        [](const std::string& l) { return l.rfind("$ ", 0) == 0; });
    for (size_t k = 0; k < block.size(); ++k) {
      // A blank line after a command's output parts it from the next command.
      if (transcript && block[k].empty() &&
          (k + 1 == block.size() || block[k + 1].rfind("$ ", 0) == 0))
        continue;
      if (transcript && block[k].rfind("$ ", 0) == 0) {
        out.push_back({block[k].substr(2), {}, true, numbers[k]});
      } else if (transcript && !out.empty() && out.back().transcript &&
                 out.back().readmeLine >= numbers.front()) {
        out.back().shown.push_back(block[k]);
      } else if (!transcript && block[k].find("build/findpath") != std::string::npos &&
                 block[k].rfind("#", 0) != 0) {
        out.push_back({block[k], {}, false, numbers[k]});
      }
    }
  };
  size_t fence = 0;  // the indent of the block's fence (a block inside a list item has one)
  while (std::getline(in, line)) {
    ++number;
    const size_t indent = std::min(line.find_first_not_of(' '), line.size());
    if (line.compare(indent, 3, "```") == 0) {
      if (inBlock && (language.empty() || language == "sh")) finish();
      inBlock = !inBlock;
      language = inBlock ? line.substr(indent + 3) : "";
      fence = indent;
      block.clear();
      numbers.clear();
      continue;
    }
    if (inBlock) {
      block.push_back(line.substr(std::min(indent, fence)));
      numbers.push_back(number);
    }
  }
  // Only what runs findpath: squeue, xdg-open and the like are the reader's business.
  std::vector<Command> findpath;
  for (Command& c : out) {
    if (c.line.find("build/findpath") != std::string::npos) findpath.push_back(std::move(c));
  }
  return findpath;
}

// What a line says apart from what varies between runs and machines: wall times and rates, and
// the OpenGL driver's name.
// (Written out by hand: GCC 12's <regex> trips -Werror=maybe-uninitialized in the sanitizer build.)
bool isDigitOrDot(char c) { return (c >= '0' && c <= '9') || c == '.'; }
bool isWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The length of a run of digits and dots at `at` (0 when there is none).
std::size_t numberAt(const std::string& s, std::size_t at) {
  std::size_t n = 0;
  while (at + n < s.size() && isDigitOrDot(s[at + n])) ++n;
  return n;
}

bool hasAt(const std::string& s, std::size_t at, const std::string& what) {
  return s.compare(at, what.size(), what) == 0;
}

// The length of one of the varying phrases starting at `at`, or 0.
std::size_t varyingAt(const std::string& s, std::size_t at) {
  // "in 1.5 s" (a whole word s), "whole job 3.2 s"
  for (const std::string lead : {"in ", "whole job "}) {
    if (!hasAt(s, at, lead)) continue;
    const std::size_t n = numberAt(s, at + lead.size());
    const std::size_t end = at + lead.size() + n + 2;
    if (n > 0 && hasAt(s, at + lead.size() + n, " s") &&
        (lead != "in " || end == s.size() || !isWordChar(s[end])))
      return end - at;
  }
  // "(12.5 ms)"
  if (s[at] == '(') {
    const std::size_t n = numberAt(s, at + 1);
    if (n > 0 && hasAt(s, at + 1 + n, " ms)")) return 1 + n + 4;
  }
  // "42.1 frames/s;"
  if (isDigitOrDot(s[at]) && (at == 0 || !isDigitOrDot(s[at - 1]))) {
    const std::size_t n = numberAt(s, at);
    if (hasAt(s, at + n, " frames/s;")) return n + 10;
  }
  // "(OSMesa, the driver's name)" and any closing parentheses that follow
  if (hasAt(s, at, "(OSMesa, ")) {
    std::size_t end = s.find(')', at);
    if (end != std::string::npos) {
      while (end < s.size() && s[end] == ')') ++end;
      return end - at;
    }
  }
  return 0;
}

std::string steady(std::string line) {
  std::string out;
  for (std::size_t i = 0; i < line.size();) {
    if (const std::size_t n = varyingAt(line, i)) {
      out += '#';
      i += n;
    } else {
      out += line[i++];
    }
  }
  return out;
}

// A folder where the README's relative paths resolve (build/findpath, assets/, tests/) and its
// outputs (renders/, swap10k.json, /tmp/...) land, away from the source tree.
std::filesystem::path sandbox() {
  const auto dir = freshDir("findpath_cli_readme");
  std::filesystem::create_directories(dir / "build");
  std::filesystem::create_directories(dir / "tmp");
  std::filesystem::create_symlink(FINDPATH_EXE, dir / "build" / "findpath");
  for (const char* d : {"assets", "tests"})
    std::filesystem::create_symlink(sourceDir() / d, dir / d);
  return dir;
}

// The text with the README's /tmp/ made the sandbox's.
std::string inSandbox(std::string text, const std::filesystem::path& dir) {
  const std::string tmp = (dir / "tmp").string() + "/";
  for (size_t at = text.find("/tmp/"); at != std::string::npos;
       at = text.find("/tmp/", at + tmp.size())) {
    text.replace(at, 5, tmp);
  }
  return text;
}

// Commands that are not run, and why.
std::string skipped(const std::string& line) {
  if (line.find("sweep.sbatch") != std::string::npos) {
    return "it submits to a Slurm cluster (tests/cluster/slurm_sweep.sh runs it on one)";
  }
  if (line.find("simulate swap10k.json") != std::string::npos) {
    return "10,000 objects over 60 s take half a minute and write a 4.3 GB trajectory";
  }
#ifndef FINDPATH_TEST_RENDER
  if (line.find("findpath render") != std::string::npos) {
    return "built without the OpenGL tests (FINDPATH_BUILD_GL_TESTS)";
  }
#endif
  return {};
}

}  // namespace

TEST_CASE("Every findpath command the README shows runs, and prints what the README shows",
          "[cli][readme]") {
  const std::vector<Command> commands = readmeCommands();
  // The README's commands: 14 in transcripts and scripts, the same render twice.
  REQUIRE(commands.size() >= 14);
  const auto dir = sandbox();
  std::set<std::string> done;
  for (const Command& c : commands) {
    INFO("README.md line " << c.readmeLine << ": " << c.line);
    const std::string why = skipped(c.line);
    if (!why.empty()) {
      WARN("not run (" << why << "): " << c.line);
      continue;
    }
    // From the findpath part of a script line on (".ci/install && cmake ... && build/findpath"),
    // without its comment; /tmp/ of the README is the sandbox's.
    const size_t and_ = c.line.rfind("&& ", c.line.find("build/findpath"));
    std::string line = inSandbox(c.line.substr(and_ == std::string::npos ? 0 : and_ + 3), dir);
    if (!c.transcript) line = line.substr(0, line.find(" #"));
    if (!done.insert(line).second) continue;  // shown twice, run once
    const std::string cmd = "cd '" + dir.string() + "' && { " + line + " ; } 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string output;
    char buf[4096];
    for (size_t got; (got = fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, got);
    const int status = pclose(pipe);
    INFO("output:\n" << output);
    if (!c.transcript) {
      CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
      continue;
    }
    std::vector<std::string> lines;
    std::istringstream got(output);
    for (std::string l; std::getline(got, l);) lines.push_back(steady(l));
    size_t from = 0;
    for (const std::string& shown : c.shown) {
      INFO("the README shows: " << shown);
      const auto it = std::find(lines.begin() + static_cast<long>(from), lines.end(),
                                steady(inSandbox(shown, dir)));
      CHECK(it != lines.end());
      if (it != lines.end()) from = static_cast<size_t>(it - lines.begin()) + 1;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("The README's sweep of 1000 runs is a grid findpath takes", "[cli][readme]") {
  // Issue 26: its "--vary alpha=1..25 --vary beta=1..40" was refused. Run on Example 1 cut to
  // 0.05 s: the grid is the README's, the runs short.
  const std::string grid = "--vary alpha=1..25 --vary beta=1..40";
  REQUIRE_THAT(readText(sourceDir() / "README.md"),
               Catch::Contains("1000 runs of Example 1 (`" + grid + "`)"));
  const auto dir = freshDir("findpath_cli_readme_grid");
  const Result r = run("sweep " + shortScenario("example1", "0.05", dir).string() + " " + grid +
                       " -q --no-plots --out " + (dir / "out").string());
  CHECK(r.code == 0);
  CHECK(csvRows(dir / "out" / "sweep.csv").size() == 1 + 1000u);
}
