// The README's and the docs' own commands, run as a reader would type them, so that they cannot
// rot: every findpath command line of their shell code blocks runs, and where a block shows what
// it prints (a "$ " transcript), every line shown must come out, in order (wall times, rates and
// the OpenGL driver's name aside). A block is not run where its fence says so, and the page says
// so beside it (the block's next paragraph opens with the note): ```sh illustration (it needs what
// a test does not have: a cluster, a display, the reader's own project) and ```sh long (it runs as
// written, but takes minutes or is a timing). Each such command is named in a warning. The render
// commands run only where the OpenGL tests are built. Lines that do not run findpath (cmake,
// squeue, xdg-open) are the reader's. And every relative link of the README and of every page
// resolves: to a file that exists, and a #fragment to a heading of the page it names.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

#include "cli_support.hpp"

using namespace findpath::test;

namespace {

// The pages, each a test case below; a page of docs/ not listed here fails a test of its own.
#define FINDPATH_DOC_PAGES(X) \
  X("docs/README.md")         \
  X("docs/scenarios.md")      \
  X("docs/commands.md")       \
  X("docs/report.md")         \
  X("docs/mathematics.md")    \
  X("docs/plugin.md")         \
  X("docs/swarms.md")         \
  X("docs/vehicle-limits.md") \
  X("docs/tuning.md")         \
  X("docs/cluster.md")        \
  X("docs/meshes.md")         \
  X("docs/benchmarks.md")     \
  X("docs/hardening.md")      \
  X("docs/limitations.md")    \
  X("docs/layout.md")         \
  X("docs/python.md")

// How a fenced block is treated, from its info string.
enum class BlockKind { Shell, Illustration, Long, Other };

struct Block {
  BlockKind kind = BlockKind::Other;
  std::string info;
  std::vector<std::string> lines;  // without the fence's indent
  std::vector<int> numbers;        // each line's number in the page
  std::string after;               // the first non-empty line after the closing fence
};

// "" and "sh": run; "sh illustration", "sh long": not run; any other language is not shell; a
// shell block with any other word is a mistake (a misspelt marker must not skip a block silently).
BlockKind kindOf(const std::string& info, std::string& error) {
  std::istringstream words(info);
  std::string language, marker, more;
  words >> language >> marker >> more;
  if (language.empty() || (language == "sh" && marker.empty())) return BlockKind::Shell;
  if (language == "bash" || language == "shell" || language == "console") {
    error = "the fence \"```" + info + "\" is shell: write ```sh, which the test runs";
    return BlockKind::Other;
  }
  if (language != "sh") return BlockKind::Other;
  if (more.empty() && marker == "illustration") return BlockKind::Illustration;
  if (more.empty() && marker == "long") return BlockKind::Long;
  error = "the fence \"```" + info + "\" is not one of ```sh, ```sh illustration, ```sh long";
  return BlockKind::Other;
}

// The note a page must give beside a block that is not run.
std::string noteFor(BlockKind kind) {
  return kind == BlockKind::Long ? "(Not run by the docs test" : "(An illustration";
}

std::vector<Block> codeBlocks(const std::string& text, std::vector<std::string>& errors) {
  std::istringstream in(text);
  std::vector<Block> out;
  std::string line;
  bool inBlock = false;
  bool wantAfter = false;
  size_t fence = 0;  // the indent of the block's fence (a block inside a list item has one)
  Block block;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t indent = std::min(line.find_first_not_of(' '), line.size());
    if (wantAfter && indent < line.size()) {
      out.back().after = line.substr(indent);
      wantAfter = false;
    }
    if (line.compare(indent, 3, "```") == 0) {
      if (inBlock) {
        out.push_back(block);
        wantAfter = true;
      } else {
        block = Block();
        block.info = line.substr(indent + 3);
        std::string error;
        block.kind = kindOf(block.info, error);
        if (!error.empty()) errors.push_back("line " + std::to_string(number) + ": " + error);
        fence = indent;
      }
      inBlock = !inBlock;
      continue;
    }
    if (inBlock) {
      block.lines.push_back(line.substr(std::min(indent, fence)));
      block.numbers.push_back(number);
    }
  }
  if (inBlock) errors.push_back("a code block is not closed");
  return out;
}

struct Command {
  std::string line;                // as the page writes it, "$ " dropped
  std::vector<std::string> shown;  // the output the page shows after it (transcripts only)
  bool transcript = false;
  int pageLine = 0;
  BlockKind kind = BlockKind::Shell;
};

// The shell commands of a page's shell blocks that run findpath; `errors` gets what is wrong
// with the page's blocks themselves (a misspelt marker, a block not run without its note).
std::vector<Command> pageCommands(const std::string& text, std::vector<std::string>& errors) {
  std::vector<Command> out;
  for (const Block& b : codeBlocks(text, errors)) {
    if (b.kind == BlockKind::Other) continue;
    if (b.kind != BlockKind::Shell && b.after.rfind(noteFor(b.kind), 0) != 0) {
      errors.push_back("line " + std::to_string(b.numbers.empty() ? 0 : b.numbers.front() - 1) +
                       ": a block marked \"" + b.info + "\" must be followed by a paragraph " +
                       "that opens \"" + noteFor(b.kind) + "\", saying why");
    }
    const bool transcript = std::any_of(b.lines.begin(), b.lines.end(),
                                        [](const std::string& l) { return l.rfind("$ ", 0) == 0; });
    const size_t first = out.size();
    for (size_t k = 0; k < b.lines.size(); ++k) {
      const std::string& l = b.lines[k];
      // A blank line after a command's output parts it from the next command.
      if (transcript && l.empty() &&
          (k + 1 == b.lines.size() || b.lines[k + 1].rfind("$ ", 0) == 0))
        continue;
      if (transcript && l.rfind("$ ", 0) == 0) {
        out.push_back({l.substr(2), {}, true, b.numbers[k], b.kind});
      } else if (transcript && out.size() > first) {
        out.back().shown.push_back(l);
      } else if (!transcript && l.find("build/findpath") != std::string::npos &&
                 l.rfind("#", 0) != 0) {
        out.push_back({l, {}, false, b.numbers[k], b.kind});
      }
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
bool isDigitOrDot(char c) {
  return (c >= '0' && c <= '9') || c == '.';
}
bool isWordChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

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

// A folder where the page's relative paths resolve (build/findpath, assets/, tests/) and its
// outputs (renders/, swap10k.json, /tmp/...) land, away from the source tree.
std::filesystem::path sandbox(const std::string& name) {
  const auto dir = freshDir(("findpath_cli_docs_" + name).c_str());
  std::filesystem::create_directories(dir / "build");
  std::filesystem::create_directories(dir / "tmp");
  std::filesystem::create_symlink(FINDPATH_EXE, dir / "build" / "findpath");
  for (const char* d : {"assets", "tests"})
    std::filesystem::create_symlink(sourceDir() / d, dir / d);
  return dir;
}

// The text with the page's /tmp/ made the sandbox's.
std::string inSandbox(std::string text, const std::filesystem::path& dir) {
  const std::string tmp = (dir / "tmp").string() + "/";
  for (size_t at = text.find("/tmp/"); at != std::string::npos;
       at = text.find("/tmp/", at + tmp.size())) {
    text.replace(at, 5, tmp);
  }
  return text;
}

// Why a command is not run, or "" where it is.
std::string skipped(const Command& c) {
  if (c.kind == BlockKind::Illustration) return "an illustration, as the page says";
  if (c.kind == BlockKind::Long) return "marked long, as the page says";
#ifndef FINDPATH_TEST_RENDER
  if (c.line.find("findpath render") != std::string::npos) {
    return "built without the OpenGL tests (FINDPATH_BUILD_GL_TESTS)";
  }
#endif
  return {};
}

// Runs every findpath command of the page at `page` (relative to the source folder).
void runPageCommands(const std::string& page, size_t atLeast) {
  std::vector<std::string> errors;
  const std::vector<Command> commands = pageCommands(readText(sourceDir() / page), errors);
  for (const std::string& e : errors) FAIL_CHECK(page << ": " << e);
  CHECK(commands.size() >= atLeast);
  std::string name = std::filesystem::path(page).stem().string();
  if (page.find('/') != std::string::npos) name = "docs_" + name;
  const auto dir = sandbox(name);
  std::set<std::string> done;
  for (const Command& c : commands) {
    INFO(page << " line " << c.pageLine << ": " << c.line);
    const std::string why = skipped(c);
    if (!why.empty()) {
      WARN(page << " line " << c.pageLine << ": not run (" << why << "): " << c.line);
      continue;
    }
    // From the findpath part of a script line on (".ci/install && cmake ... && build/findpath"),
    // without its comment; /tmp/ of the page is the sandbox's.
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
      INFO("the page shows: " << shown);
      const auto it = std::find(lines.begin() + static_cast<long>(from), lines.end(),
                                steady(inSandbox(shown, dir)));
      CHECK(it != lines.end());
      if (it != lines.end()) from = static_cast<size_t>(it - lines.begin()) + 1;
    }
  }
  std::filesystem::remove_all(dir);
}

// The anchor GitHub gives a heading: lower case, spaces to '-', punctuation other than '-' and '_'
// dropped (bytes of UTF-8 letters kept); a repeated one gets -1, -2, ...
std::set<std::string> anchorsOf(const std::string& text) {
  std::set<std::string> anchors;
  std::map<std::string, int> seen;
  std::istringstream in(text);
  bool inBlock = false;
  for (std::string line; std::getline(in, line);) {
    const size_t indent = std::min(line.find_first_not_of(' '), line.size());
    if (line.compare(indent, 3, "```") == 0) inBlock = !inBlock;
    if (inBlock || line.rfind("#", 0) != 0) continue;
    const size_t start = line.find_first_not_of('#');
    if (start == std::string::npos || line[start] != ' ') continue;
    std::string anchor;
    for (char c : line.substr(start + 1)) {
      const auto u = static_cast<unsigned char>(c);
      if (std::isalnum(u) || c == '-' || c == '_' || u >= 0x80) {
        anchor += static_cast<char>(std::tolower(u));
      } else if (c == ' ') {
        anchor += '-';
      }
    }
    const int n = seen[anchor]++;
    anchors.insert(n == 0 ? anchor : anchor + "-" + std::to_string(n));
  }
  return anchors;
}

// The targets of the inline links and images of a page, outside code blocks and code spans,
// with their line numbers.
std::vector<std::pair<int, std::string>> linkTargets(const std::string& text) {
  std::vector<std::pair<int, std::string>> out;
  std::istringstream in(text);
  bool inBlock = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const size_t indent = std::min(line.find_first_not_of(' '), line.size());
    if (line.compare(indent, 3, "```") == 0) {
      inBlock = !inBlock;
      continue;
    }
    if (inBlock) continue;
    // Code spans are not links.
    std::string plain;
    bool inSpan = false;
    for (char c : line) {
      if (c == '`')
        inSpan = !inSpan;
      else if (!inSpan)
        plain += c;
    }
    for (size_t at = plain.find("]("); at != std::string::npos; at = plain.find("](", at + 2)) {
      const size_t end = plain.find(')', at + 2);
      if (end == std::string::npos) continue;
      std::string target = plain.substr(at + 2, end - at - 2);
      target = target.substr(0, target.find(' '));  // a title after the target
      out.emplace_back(number, target);
    }
  }
  return out;
}

// What is wrong with the relative links of the page `page` (its path relative to `root`), one
// line each.
std::vector<std::string> brokenLinks(const std::filesystem::path& root, const std::string& page,
                                     const std::string& text) {
  std::vector<std::string> broken;
  for (const auto& [number, target] : linkTargets(text)) {
    if (target.empty()) {
      broken.push_back(page + " line " + std::to_string(number) + ": an empty link");
      continue;
    }
    if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
    const size_t hash = target.find('#');
    const std::string file = target.substr(0, hash);
    const std::string fragment = hash == std::string::npos ? "" : target.substr(hash + 1);
    const std::filesystem::path resolved =
        file.empty() ? std::filesystem::path(page)
                     : (std::filesystem::path(page).parent_path() / file).lexically_normal();
    const std::string where = page + " line " + std::to_string(number) + ": " + target;
    if (!std::filesystem::exists(root / resolved)) {
      broken.push_back(where + ": " + resolved.generic_string() + " does not exist");
      continue;
    }
    if (fragment.empty()) continue;
    const std::string linked = file.empty() ? text : readText(root / resolved);
    if (!anchorsOf(linked).count(fragment)) {
      broken.push_back(where + ": " + resolved.generic_string() + " has no heading #" + fragment);
    }
  }
  return broken;
}

void checkLinks(const std::string& page) {
  const std::vector<std::string> broken =
      brokenLinks(sourceDir(), page, readText(sourceDir() / page));
  for (const std::string& b : broken) FAIL_CHECK(b);
  CHECK(broken.empty());
}

void checkPage(const std::string& page) {
  REQUIRE(std::filesystem::is_regular_file(sourceDir() / page));
  checkLinks(page);
  runPageCommands(page, 0);
}

}  // namespace

TEST_CASE("Every findpath command the README shows runs, and prints what the README shows",
          "[cli][readme]") {
  // The README's commands: 8 in transcripts and scripts, the same render twice.
  runPageCommands("README.md", 8);
}

TEST_CASE("Every relative link of the README resolves", "[cli][readme]") {
  checkLinks("README.md");
}

#define FINDPATH_PAGE_TEST(page)                                                        \
  TEST_CASE(page                                                                        \
            ": every findpath command runs and prints what the page shows, and every link " \
            "resolves",                                                                 \
            "[cli][readme][docs]") {                                                    \
    checkPage(page);                                                                    \
  }
FINDPATH_DOC_PAGES(FINDPATH_PAGE_TEST)

#define FINDPATH_PAGE_NAME(page) page,
TEST_CASE("Every page of docs/ is one the docs test checks", "[cli][readme][docs]") {
  const std::set<std::string> known = {FINDPATH_DOC_PAGES(FINDPATH_PAGE_NAME)};
  size_t pages = 0;
  for (const auto& entry : std::filesystem::directory_iterator(sourceDir() / "docs")) {
    if (entry.path().extension() != ".md") continue;
    ++pages;
    const std::string page = "docs/" + entry.path().filename().string();
    INFO(page << " has no test case: add it to FINDPATH_DOC_PAGES in tests/app/readme_test.cpp");
    CHECK(known.count(page) == 1);
  }
  CHECK(pages >= known.size());
}

TEST_CASE("The docs test finds a broken link, a misspelt marker and a block without its note",
          "[cli][readme][docs]") {
  const std::string page =
      "# A page\n"
      "## Its second heading, with `code`\n"
      "[fine](README.md) [self](#a-page) [other](docs/layout.md#the-run-pipeline)\n"
      "[gone](nowhere.md) [no heading](#nothing-here) [web](https://example.org/x.md)\n"
      "`[in code](nowhere-either.md)` [second](#its-second-heading-with-code)\n"
      "```sh\n[in a block](nowhere-at-all.md)\nbuild/findpath simulate a.json\n```\n"
      "```sh lon\nbuild/findpath simulate b.json\n```\n"
      "```sh long\nbuild/findpath simulate c.json\n```\n"
      "No note.\n"
      "```sh illustration\n$ build/findpath simulate d.json\nwhat it prints\n```\n"
      "(An illustration: it needs a cluster.)\n";
  const std::vector<std::string> broken = brokenLinks(sourceDir(), "README.md", page);
  REQUIRE(broken.size() == 2);
  CHECK_THAT(broken[0], Catch::Contains("nowhere.md does not exist"));
  CHECK_THAT(broken[1], Catch::Contains("has no heading #nothing-here"));

  std::vector<std::string> errors;
  const std::vector<Command> commands = pageCommands(page, errors);
  REQUIRE(errors.size() == 2);
  CHECK_THAT(errors[0], Catch::Contains("\"```sh lon\" is not one of"));
  CHECK_THAT(errors[1], Catch::Contains("must be followed by a paragraph that opens \"(Not run"));
  // The misspelt block is no shell block at all: it is reported, not run.
  REQUIRE(commands.size() == 3);
  CHECK(skipped(commands[0]).empty());
  CHECK(skipped(commands[1]) == "marked long, as the page says");
  CHECK(skipped(commands[2]) == "an illustration, as the page says");
  CHECK(commands[2].shown == std::vector<std::string>{"what it prints"});
}

TEST_CASE("The sweep of 1000 runs in docs/cluster.md is a grid findpath takes", "[cli][readme]") {
  // Issue 26: its "--vary alpha=1..25 --vary beta=1..40" was refused. Run on Example 1 cut to
  // 0.05 s: the grid is the page's, the runs short.
  const std::string grid = "--vary alpha=1..25 --vary beta=1..40";
  REQUIRE_THAT(readText(sourceDir() / "docs" / "cluster.md"),
               Catch::Contains("1000 runs of Example 1 (`" + grid + "`)"));
  const auto dir = freshDir("findpath_cli_readme_grid");
  const Result r = run("sweep " + shortScenario("example1", "0.05", dir).string() + " " + grid +
                       " -q --no-plots --out " + (dir / "out").string());
  CHECK(r.code == 0);
  CHECK(csvRows(dir / "out" / "sweep.csv").size() == 1 + 1000u);
}

namespace {

// The text of a page outside its code blocks: what its `spans` cite.
std::vector<std::string> citedSpans(const std::string& page) {
  std::vector<std::string> spans;
  bool block = false;
  std::istringstream in(page);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      block = !block;
      continue;
    }
    if (block) continue;
    for (size_t a = line.find('`'); a != std::string::npos; a = line.find('`', a + 1)) {
      const size_t b = line.find('`', a + 1);
      if (b == std::string::npos) break;
      spans.push_back(line.substr(a + 1, b - a - 1));
      a = b;
    }
  }
  return spans;
}

bool isPath(const std::string& s) {
  for (const char* root : {"lib/", "app/", "tests/", "assets/", "cmake/", ".ci/"}) {
    if (s.rfind(root, 0) == 0)
      return s.find_first_of(" *<>") == std::string::npos && s.find("...") == std::string::npos;
  }
  return false;
}

// A name as code spells one (camelCase, or with ::): a function, a class or a member.
bool isCodeName(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  bool camel = s.find("::") != std::string::npos;
  for (size_t k = 0; k < s.size(); ++k) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    if (!(std::isalnum(c) || c == '_' || c == ':')) return false;
    if (k > 0 && std::isupper(c) && std::islower(static_cast<unsigned char>(s[k - 1]))) camel = true;
  }
  return camel;
}

// Every identifier of the code under lib/, app/ and tests/.
std::set<std::string> codeNames() {
  std::set<std::string> names;
  for (const char* root : {"lib", "app", "tests"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(sourceDir() / root)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".py")) continue;
      const std::string text = readText(e.path());
      std::string word;
      for (const char ch : text + " ") {
        if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') {
          word += ch;
        } else if (!word.empty()) {
          names.insert(word);
          word.clear();
        }
      }
    }
  }
  return names;
}

}  // namespace

TEST_CASE("Every path a page cites exists, and every name docs/layout.md cites is in the code",
          "[cli][readme][docs]") {
  std::vector<std::string> pages = {"README.md"};
  for (const auto& e : std::filesystem::directory_iterator(sourceDir() / "docs"))
    if (e.path().extension() == ".md") pages.push_back("docs/" + e.path().filename().string());
  const std::set<std::string> names = codeNames();
  REQUIRE(names.count("runEngines") == 1);
  int paths = 0, cited = 0;
  for (const std::string& page : pages) {
    for (std::string s : citedSpans(readText(sourceDir() / page))) {
      if (isPath(s)) {
        while (!s.empty() && s.back() == '/') s.pop_back();
        ++paths;
        INFO(page << " cites " << s);
        CHECK(std::filesystem::exists(sourceDir() / s));
      } else if (page == "docs/layout.md" && isCodeName(s)) {
        const std::string name = s.substr(s.rfind(':') == std::string::npos ? 0 : s.rfind(':') + 1);
        ++cited;
        INFO(page << " cites " << s);
        CHECK(names.count(name) == 1);
      }
    }
  }
  CHECK(paths > 20);
  CHECK(cited > 20);
  // The checks find what they look for.
  CHECK(isPath("lib/core/src/rk4.cpp"));
  CHECK_FALSE(isPath("tests/core/..."));
  CHECK(isCodeName("core::analyse"));
  CHECK(isCodeName("writeRunFiles"));
  CHECK_FALSE(isCodeName("report.json"));
  CHECK(names.count("runBullet") == 1);  // a test helper: layout.md no longer places it in lib/
}
