// findpath: the command-line tool. Each command lives in its own file (commands.hpp); this file
// registers them, parses, and runs the one that was asked for.
#include <algorithm>
#include <csignal>
#include <iostream>
#include <map>

#include "commands.hpp"
#include "findpath/core/format.hpp"

namespace {

// The command nearest to a misspelt one, if any is near (at most two edits).
std::string nearest(const std::string& word, const std::vector<findpath::Command>& commands) {
  std::vector<std::string> names;
  for (const findpath::Command& c : commands) names.push_back(c.app->get_name());
  return findpath::nearestWord(word, names);
}

// The first "--name" of argv from `from` that `cmd` has no option of, with the nearest one it
// has ("" if every one is known): CLI11 alone says only "arguments were not expected". The values
// a known option takes are passed over (CLI11 takes them whatever they look like: `--out --x`),
// and with --help nothing is refused (the help is what was asked for). For the top level
// (`top`), only the words before the command are its own.
std::pair<std::string, std::string> unknownOption(const CLI::App& cmd, int argc, char** argv,
                                                  int from, bool top) {
  std::map<std::string, const CLI::Option*> known;
  for (const CLI::Option* o : cmd.get_options()) {
    for (const std::string& n : o->get_lnames()) known["--" + n] = o;
    for (const std::string& n : o->get_snames()) known["-" + n] = o;
  }
  std::vector<std::string> names;
  for (const auto& [name, option] : known) {
    if (name.size() > 2) names.push_back(name);
  }
  for (int k = from; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--" || (top && arg[0] != '-')) break;
    if (arg == "--help" || arg == "-h") return {};
  }
  for (int k = from; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--" || (top && arg[0] != '-')) break;  // what follows is not its option
    if (arg.size() < 2 || arg[0] != '-' || arg == "-") continue;
    const bool isLong = arg.compare(0, 2, "--") == 0;
    const std::string name = isLong ? arg.substr(0, arg.find('=')) : arg.substr(0, 2);
    const auto it = known.find(name);
    if (it == known.end()) {
      if (!isLong) continue;  // a short flag of CLI11's own, or a negative number: CLI11 judges
      return {name, findpath::nearestWord(name, names)};
    }
    const bool inline_ = isLong ? arg.find('=') != std::string::npos : arg.size() > 2;
    if (!inline_) k += std::max(0, it->second->get_items_expected_min());
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  namespace fp = findpath;
  CLI::App app{
      "findpath: n objects steered to their targets in 3D by Liapunov feedback controllers\n"
      "(Solving the Three-Dimensional Findpath Problem via Liapunov's Method).\n"
      "Exit codes: 0 success; 1 a contact or overlap, or the run failed; 3 no contact, but some "
      "object did not arrive; 2 bad input or usage; 130 interrupted (each command's --help says "
      "which it gives)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("findpath ") + FINDPATH_VERSION);
  // Every message reads "findpath: WHERE: WHAT", CLI11's own included, and says where help is.
  const std::string help = argc > 1 && argv[1][0] != '-'
                               ? "findpath " + std::string(argv[1]) + " --help"
                               : "findpath --help";
  app.failure_message([help](const CLI::App*, const CLI::Error& e) {
    return "findpath: " + std::string(e.what()) + " (see " + help + ")\n";
  });
  // A dead ffmpeg must be an error from write(), not a silent death by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  std::vector<fp::Command> commands = {
      fp::addSimulate(app), fp::addValidate(app), fp::addRender(app),  fp::addSweep(app),
      fp::addMerge(app),    fp::addTune(app),     fp::addGenerate(app)};
#ifdef FINDPATH_WITH_VIEWER
  commands.push_back(fp::addView(app));
#endif
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    bool known = false;
    for (const fp::Command& c : commands) known |= c.app->get_name() == word;
    if (!known) {
      const std::string near = nearest(word, commands);
      std::string list;
      for (const fp::Command& c : commands) list += (list.empty() ? "" : ", ") + c.app->get_name();
      std::cerr << "findpath: " << word << ": unknown command"
                << (near.empty() ? "" : "; did you mean \"" + near + "\"?")
                << " (commands: " << list << ")\n";
      return fp::kExitBadInput;
    }
  }
  // A misspelt option, named with the nearest one: "--ot" is "--out".
  const CLI::App* chosen = &app;
  for (const fp::Command& c : commands) {
    if (argc > 1 && c.app->get_name() == argv[1]) chosen = c.app;
  }
  if (const auto [name, near] =
          unknownOption(*chosen, argc, argv, chosen == &app ? 1 : 2, chosen == &app);
      !name.empty()) {
    std::cerr << "findpath: " << name << ": unknown option"
              << (chosen == &app ? "" : " of " + chosen->get_name())
              << (near.empty() ? "" : "; did you mean \"" + near + "\"?") << " (see " << help
              << ")\n";
    return fp::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? fp::kExitOk : fp::kExitBadInput;
  }
  for (const fp::Command& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (...) {
      return fp::reportError(std::current_exception());
    }
  }
  return fp::kExitBadInput;
}
