// findpath: the command-line tool. Each command lives in its own file (commands.hpp); this file
// registers them, parses, and runs the one that was asked for.
#include <csignal>
#include <iostream>

#include "commands.hpp"
#include "findpath/core/format.hpp"

namespace {

// The command nearest to a misspelt one, if any is near (at most two edits).
std::string nearest(const std::string& word, const std::vector<findpath::Command>& commands) {
  std::vector<std::string> names;
  for (const findpath::Command& c : commands) names.push_back(c.app->get_name());
  return findpath::nearestWord(word, names);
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
