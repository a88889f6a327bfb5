#include "cli.hpp"

#include <charconv>
#include <cmath>
#include <csignal>
#include <iostream>
#include <limits>
#include <new>
#include <thread>

#include "findpath/core/format.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/core/scenario.hpp"
#include "findpath/io/output.hpp"
#include "findpath/media/png.hpp"
#include "findpath/platform/context.hpp"
#include "findpath/platform/memory.hpp"
#include "findpath/render/renderer.hpp"

namespace findpath {

namespace {

// Set by SIGINT and SIGTERM: the one piece of global state, as a signal handler can reach
// nothing else.
std::atomic<bool> gStop{false};
extern "C" void onStopSignal(int) {
  gStop = true;
}

CLI::Validator bounded(const std::string& want, std::function<bool(double)> ok) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::optional<double> v = decimalNumber(text);
        if (!v || !ok(*v)) return "expected a number " + want + ", got " + text;
        return {};
      },
      "NUMBER " + want);
}

}  // namespace

std::optional<double> decimalNumber(const std::string& text) {
  // from_chars reads decimal alone, and no '+'.
  const char* begin = text.data() + (text.size() > 1 && text[0] == '+' && text[1] != '-');
  const char* end = text.data() + text.size();
  double v = 0.0;
  const auto res = std::from_chars(begin, end, v, std::chars_format::general);
  if (begin == end || res.ec != std::errc() || res.ptr != end || !std::isfinite(v)) return {};
  return v;
}

CLI::Validator atLeast(double lo, bool strict) {
  return bounded(std::string(strict ? "> " : ">= ") + formatNumber(lo, 6),
                 [=](double v) { return strict ? v > lo : v >= lo; });
}

CLI::Validator within(double lo, double hi) {
  return bounded("in [" + formatNumber(lo, 6) + ", " + formatNumber(hi, 6) + "]",
                 [=](double v) { return v >= lo && v <= hi; });
}

CLI::Validator wholeWithin(unsigned long long lo, unsigned long long hi, const std::string& why) {
  // A bound as large as an int's is a limit of the type, not of the option: said only if reached.
  const bool small = hi < static_cast<unsigned long long>(std::numeric_limits<int>::max());
  const std::string want = small ? "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"
                                 : ">= " + std::to_string(lo);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        unsigned long long v = 0;
        const char* end = text.data() + text.size();
        const auto res = std::from_chars(text.data(), end, v);
        const bool digits = !text.empty() && text[0] != '+' && res.ptr == end;
        if (!digits || (res.ec == std::errc() && v < lo) || (small && v > hi)) {
          return "expected a whole number " + want + ", got " + text + why;
        }
        if (res.ec != std::errc() || v > hi) {
          return "expected a whole number from " + std::to_string(lo) + " to " +
                 std::to_string(hi) + ", got " + text + why;
        }
        return {};
      },
      "INTEGER " + want);
}

int mostThreads() {
  return static_cast<int>(std::max(1024u, 4 * std::thread::hardware_concurrency()));
}

CLI::Validator threadCount() {
  return wholeWithin(0, static_cast<unsigned long long>(mostThreads()),
                     " (0: every core; more threads than cores only slow a run)");
}

CLI::Validator oneOf(std::vector<std::string> choices) {
  std::string list;
  for (size_t k = 0; k < choices.size(); ++k) {
    list += (k == 0 ? "" : k + 1 == choices.size() ? " or " : ", ") + choices[k];
  }
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        for (const std::string& c : choices) {
          if (text == c) return {};
        }
        return "expected " + list + ", got \"" + text + "\"";
      },
      list);
}

void requireMemory(const std::string& option, double count, const std::string& unit,
                   double bytesEach, const std::string& expected) {
  const double available = availableMemory();
  const double need = count * bytesEach;
  if (available <= 0.0 || need <= kMemoryShare * available) return;
  auto whole = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.0f", v);
    return std::string(text);
  };
  throw UsageError(option, whole(count) + " " + unit + " need about " + formatBytes(need) +
                               ", and findpath uses at most " + formatNumber(100 * kMemoryShare) +
                               "% of the " + formatBytes(available) +
                               " this machine has available; expected " + expected + " (at most " +
                               whole(std::floor(kMemoryShare * available / bytesEach)) + " " +
                               unit + " fit)");
}

void exitCodes(CLI::App* cmd, const std::string& codes) {
  cmd->footer("Exit codes: " + codes);
}

void addRunOptions(CLI::App* cmd, RunOptions& a, std::vector<std::string>* several,
                   const std::string& suffix) {
  if (several) {
    cmd->add_option("scenarios", *several,
                    "Scenario files (JSON, schema 1; see docs/scenarios.md; several give one line "
                    "each and a table)")
        ->required();
  } else {
    cmd->add_option("scenario", a.scenario, "Scenario file (JSON, schema 1; see docs/scenarios.md)")
        ->required();
  }
  cmd->add_option("--controller", a.controller,
                  "gradient: u = -dL/dx - K r, so L falls as proved (default);\n"
                  "paper: eq. (4)-(6) as printed. Overrides the scenario's choice.")
      ->check(oneOf({"gradient", "paper"}));
  cmd->add_option("--avoidance", a.avoidance,
                  "point: keep each object's centre out of what it avoids (the paper);\n"
                  "solid: keep the spheres apart. Overrides the scenario's choice.")
      ->check(oneOf({"point", "solid"}));
  cmd->add_option("--out", a.out,
                  several ? "Output folder (default renders/<scenario name>/; with several "
                            "scenarios, DIR/<scenario name>/)"
                          : "Output folder (default: renders/<scenario name>" + suffix + "/)")
      ->check(CLI::Validator(
          [](std::string& dir) {
            return dir.empty() ? std::string(
                                     "expected a folder, got an empty text (leave --out "
                                     "out for the default)")
                               : std::string();
          },
          ""));
  cmd->add_option("--threads", a.threads,
                  "Controller threads for large scenes (default 0: all cores); results are "
                  "bit-identical for any value")
      ->check(threadCount());
  cmd->add_flag("-q,--quiet", a.quiet, "Print nothing but errors");
  cmd->add_flag("--no-plots", a.noPlots, "Skip plots/ and index.html (they need gnuplot)");
}

void catchStopSignals() {
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
}

const std::atomic<bool>& stopFlag() {
  return gStop;
}

void addTrajectoryOption(CLI::App* cmd, std::string& format) {
  cmd->add_option("--trajectory", format,
                  "How the samples are written as the run goes: csv (trajectory.csv), npy "
                  "(trajectory.npy and time.npy, for NumPy and pandas), none, or auto (default: "
                  "csv up to a million rows, else npy)")
      ->check(oneOf({"auto", "csv", "npy", "none"}));
}

int reportError(const std::exception_ptr& error) {
  auto say = [](const std::string& message, int code) {
    std::cerr << "findpath: " << message << "\n";
    return code;
  };
  try {
    std::rethrow_exception(error);
  } catch (const ScenarioError& e) {
    return say(e.what(), kExitBadInput);
  } catch (const MemoryError& e) {
    return say(e.what(), kExitBadInput);
  } catch (const UsageError& e) {
    return say(e.what(), kExitBadInput);
  } catch (const OutputError& e) {
    return say(e.what(), kExitBadInput);
  } catch (const MemoryLimitError& e) {
    return say(e.what(), kExitBadInput);
  } catch (const ContextError& e) {
    return say(std::string("no OpenGL context: ") + e.what(), kExitFailed);
  } catch (const RenderError& e) {
    return say(std::string("rendering failed: ") + e.what(), kExitFailed);
  } catch (const MediaError& e) {
    return say(e.what(), kExitFailed);
  } catch (const std::bad_alloc&) {
    // The estimates refuse what is known to be too large up front; this is what they missed.
    return say("out of memory (try a shorter run, a larger step or fewer --jobs)", kExitFailed);
  } catch (const std::exception& e) {
    return say(std::string("unexpected error: ") + e.what(), kExitFailed);
  }
}

}  // namespace findpath
