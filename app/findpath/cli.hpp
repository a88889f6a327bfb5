// What every command of the CLI shares: exit codes, the usage error, the options of a run, the
// number validators, and the one place where an error becomes a message and an exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace findpath {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;    // the run failed (diverged, left D(L)) or, judged, touched
constexpr int kExitBadInput = 2;  // a scenario, an option or an output folder is wrong
constexpr int kExitInterrupted = 130;

// An option the user got wrong: which option, and what was expected. Reads
// "findpath: OPTION: WHAT".
class UsageError : public std::runtime_error {
 public:
  UsageError(std::string option, const std::string& what)
      : std::runtime_error(option + ": " + what), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

// What every command that runs a scenario takes.
struct RunOptions {
  std::string scenario;
  std::string controller;  // "", "gradient", "paper": overrides the scenario's
  std::string avoidance;   // "", "point", "solid"
  std::string out;         // the output folder; empty: renders/<scenario name>/
  int threads = 0;         // controller threads, 0 = all cores
  bool quiet = false;
  // The summary a command prints on standard output when not quiet; the Python module's verbs
  // return theirs instead, and their progress= shows the progress lines alone.
  bool summary = true;
  bool noPlots = false;
};

// The scenario positional, --controller, --avoidance, --out, --threads, -q and --no-plots.
// `several`: the command takes one or more scenario files (validate), gathered there. `suffix`:
// what outputDir adds to the scenario's name for the default folder ("-sweep", "-tune").
void addRunOptions(CLI::App* command, RunOptions& options,
                   std::vector<std::string>* several = nullptr, const std::string& suffix = "");
// --trajectory csv|npy|none|auto, where a command writes the run's samples.
void addTrajectoryOption(CLI::App* command, std::string& format);

// A whole argument read as a finite decimal number ("16", "+2.5", "-1e-3"), none otherwise: no
// hexadecimal ("0x10", which strtod takes as 16), spaces, infinity or NaN. Every number option.
std::optional<double> decimalNumber(const std::string& text);
// Number options as findpath says everything else: what was expected and what came. NaN and
// infinity are outside every bound (CLI11's Range lets NaN through).
CLI::Validator atLeast(double lo, bool strict = false);
CLI::Validator within(double lo, double hi);
// Whole-number options: digits only (no sign, point or exponent), within [lo, hi], so that
// CLI11 never reports "Could not convert" and a negative seed never wraps around.
// `why`, where given, follows the message.
CLI::Validator wholeWithin(unsigned long long lo, unsigned long long hi,
                           const std::string& why = "");
// The most threads (--threads) or parallel runs (--jobs) a command takes: 1024, or 4 per core on
// a machine with more; beyond the cores they only slow a run, and each costs a stack.
int mostThreads();
// --threads or --jobs N: 0 (every core) to mostThreads().
CLI::Validator threadCount();

// A word among `choices`: "expected gradient or paper, got \"best\"".
CLI::Validator oneOf(std::vector<std::string> choices);

// Refuses up front (UsageError naming `option`) what would need more than findpath's share of
// this machine's memory: "N UNIT need about X, and findpath uses at most 80% of the Y this
// machine has available; expected EXPECTED (at most M UNIT fit)".
void requireMemory(const std::string& option, double count, const std::string& unit,
                   double bytesEach, const std::string& expected);

// "Exit codes: ..." at the end of a command's --help: what each code it gives means.
void exitCodes(CLI::App* command, const std::string& codes);

// A registered subcommand and what runs it once parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// From here on SIGINT and SIGTERM only set the flag that stopFlag() returns: the command
// stops at the step under way (of a run, or the frame being drawn), keeps what is whole, and
// exits 130.
void catchStopSignals();
const std::atomic<bool>& stopFlag();

// Prints the error of a failed command as "findpath: WHERE: WHAT" on standard error and returns
// its exit code: 2 for bad input (scenario, option, memory, output folder), 1 otherwise.
int reportError(const std::exception_ptr& error);

}  // namespace findpath
