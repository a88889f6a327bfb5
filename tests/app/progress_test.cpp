// The progress bars, black box, on a pseudo-terminal of a given width: every redraw fits it, and
// follows a resize.
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>

#include <string>
#include <vector>

#include "cli_support.hpp"
#include "findpath/core/format.hpp"

using namespace findpath::test;

namespace {

struct Screen {
  int code = -1;
  // Everything findpath wrote to the terminal, and how much of it had come before the resize.
  std::string text;
  size_t resizedAt = std::string::npos;
};

// findpath with `args` (after `prefix`, VAR=VALUE words) on a terminal `columns` wide (0: one
// that does not say); with `resizeTo`, the terminal is made that wide once the first bar shows.
Screen onTerminal(const std::string& args, unsigned short columns, const std::string& prefix = "",
                  unsigned short resizeTo = 0) {
  const std::string cmd =
      "cd '" + sourceDir().string() + "' && " + prefix + " exec '" FINDPATH_EXE "' " + args;
  winsize ws{};
  ws.ws_row = 24;
  ws.ws_col = columns;
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, &ws);
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // Lines end in "\n" alone, so that a redraw ("\r...") tells itself apart from a line.
    termios t{};
    tcgetattr(STDOUT_FILENO, &t);
    t.c_oflag &= ~static_cast<tcflag_t>(ONLCR);
    tcsetattr(STDOUT_FILENO, TCSANOW, &t);
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  Screen s;
  char buf[4096];
  for (;;) {
    pollfd p{master, POLLIN, 0};
    if (poll(&p, 1, 30000) <= 0) break;
    const ssize_t got = read(master, buf, sizeof buf);
    if (got <= 0) break;  // EIO once findpath's side closes
    s.text.append(buf, static_cast<size_t>(got));
    if (resizeTo && s.resizedAt == std::string::npos && s.text.find('%') != std::string::npos) {
      ws.ws_col = resizeTo;
      ioctl(master, TIOCSWINSZ, &ws);  // the kernel sends findpath SIGWINCH
      s.resizedAt = s.text.size();
    }
  }
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  s.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return s;
}

// The redraws in `text` from `from` on: what follows a "\r" up to the next "\r" or the end (a
// line of output, ended by "\n", is none).
std::vector<std::string> redraws(const std::string& text, size_t from = 0) {
  std::vector<std::string> out;
  for (size_t at = text.find('\r', from); at != std::string::npos;) {
    const size_t end = text.find_first_of("\r\n", at + 1);
    if (end == std::string::npos || text[end] == '\r') {
      out.push_back(text.substr(at + 1, end == std::string::npos ? end : end - at - 1));
    }
    at = end == std::string::npos ? end : text.find('\r', end);
  }
  return out;
}

// Every redraw fits in `columns` (the last one free) and keeps the percentage and the time left.
void checkFits(const std::vector<std::string>& drawn, int columns) {
  int bars = 0;
  for (const std::string& d : drawn) {
    INFO("redraw: \"" << d << "\" at " << columns << " columns");
    CHECK(findpath::textColumns(d) < columns);
    if (d.find_first_not_of(' ') == std::string::npos) continue;  // a clearing
    ++bars;
    CHECK_THAT(d, Catch::Contains("%"));
    CHECK_THAT(d, Catch::Contains(" left"));
  }
  CHECK(bars > 0);
}

}  // namespace

TEST_CASE("progress: every redraw fits the terminal's width, whatever the command",
          "[cli][progress]") {
  const auto dir = madeDir("findpath_cli_progress_width");
  // A long name: the label ("validate NAME") is shortened, not the numbers.
  std::string text = readText(scenarioPath("example1"));
  text.replace(text.find("\"name\": \"example1\""), 18,
               "\"name\": \"example1-with-a-name-much-longer-than-any-terminal-line-would-hold-"
               "so-that-it-must-be-shortened\"");
  findpath::test::writeText(dir / "long.json", text);
  for (unsigned short columns : {80, 50, 30}) {
    const Screen s = onTerminal(
        "validate " + (dir / "long.json").string() + " --no-plots --out " + (dir / "v").string(),
        columns);
    CHECK(s.code == 0);
    checkFits(redraws(s.text), columns);
  }
  const Screen sweep = onTerminal(
      "sweep assets/scenarios/example1.json --vary alpha=4,6,8 "
      "--no-plots --out " +
          (dir / "s").string(),
      40);
  CHECK(sweep.code == 0);
  checkFits(redraws(sweep.text), 40);
}

TEST_CASE("progress: a terminal that does not say its width is taken at $COLUMNS",
          "[cli][progress]") {
  const auto dir = madeDir("findpath_cli_progress_columns");
  const Screen s = onTerminal(
      "simulate assets/scenarios/example1.json --no-plots --out " + (dir / "out").string(), 0,
      "COLUMNS=45");
  CHECK(s.code == 0);
  checkFits(redraws(s.text), 45);
}

TEST_CASE("progress: a resized terminal gets redraws of its new width", "[cli][progress]") {
  const auto dir = madeDir("findpath_cli_progress_resize");
  // 41 runs of about 40 ms, one at a time: redraws after the resize (ten a second at most).
  const Screen s = onTerminal(
      "sweep assets/scenarios/example1.json --vary alpha=2..12..0.25 "
      "--jobs 1 --no-plots --out " +
          (dir / "out").string(),
      120, "", 40);
  CHECK(s.code == 0);
  REQUIRE(s.resizedAt != std::string::npos);
  std::vector<std::string> after = redraws(s.text, s.resizedAt);
  // The redraw under way when the terminal changed may have read the old width.
  REQUIRE(after.size() >= 3);
  after.erase(after.begin());
  checkFits(after, 40);
}
