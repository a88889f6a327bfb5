// findpath merge: the shards of one sweep (`sweep --shard`, a Slurm array, MPI-less clusters)
// into the folder one `findpath sweep` on one machine writes, byte for byte. Refuses shards of
// different sweeps, a shard given twice, a missing or unfinished shard, naming which.
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include "commands.hpp"
#include "findpath/io/output.hpp"
#include "findpath/io/scenario_json.hpp"
#include "study.hpp"

namespace findpath {

namespace {

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool quiet = false, noPlots = false, restart = false;
};

struct Part {
  std::filesystem::path dir;
  SweepSummary summary;
  Shard shard;
};

std::string readAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw OutputError(file.string() + ": cannot be read; expected the file a sweep writes");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// DIR itself if it holds a sweep's report.json, else its shard-I-of-N folders.
std::vector<std::filesystem::path> expand(const std::string& dir) {
  const std::filesystem::path d(dir);
  if (!std::filesystem::is_directory(d)) {
    throw UsageError(dir, std::filesystem::exists(d)
                              ? "is a file; expected a shard's folder or a sweep's --out"
                              : "does not exist; expected a shard's folder or a sweep's --out");
  }
  if (std::filesystem::exists(d / "report.json")) return {d};
  std::vector<std::filesystem::path> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(d, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name.rfind("shard-", 0) == 0 &&
        std::filesystem::exists(e.path() / "report.json"))
      found.push_back(e.path());
  }
  if (found.empty()) {
    throw UsageError(dir,
                     "holds no shard of a sweep; expected a folder `findpath sweep --shard` "
                     "wrote (with report.json), or one holding shard-I-of-N folders");
  }
  std::sort(found.begin(), found.end());
  return found;
}

int merge(const MergeArgs& a) {
  std::vector<Part> parts;
  for (const std::string& d : a.dirs) {
    for (const auto& dir : expand(d)) {
      Part p;
      p.dir = dir;
      const std::optional<SweepSummary> summary = readSweepReport(dir / "report.json");
      if (!summary) throw UsageError(dir.string(), "report.json cannot be read");
      p.summary = *summary;
      if (p.summary.shard.empty()) {
        throw UsageError(dir.string(), "is a whole sweep, not a shard; nothing to merge");
      }
      p.shard = parseShard(p.summary.shard);
      parts.push_back(std::move(p));
    }
  }
  const Part& first = parts.front();
  const StudyIdentity identity = identityOf(first.summary);
  const long long count = first.shard.count;
  std::map<long long, const Part*> byIndex;
  for (const Part& p : parts) {
    const std::string differs = identityOf(p.summary).differences(identity);
    if (p.summary.fingerprint != first.summary.fingerprint) {
      throw UsageError(p.dir.string(), "is a shard of another sweep than " + first.dir.string() +
                                           " (" +
                                           (differs.empty() ? "another fingerprint" : differs) +
                                           "); expected shards of one sweep");
    }
    if (p.shard.count != count) {
      throw UsageError(p.dir.string(), "is shard " + p.summary.shard + ", of " +
                                           std::to_string(p.shard.count) + " shards, but " +
                                           first.dir.string() + " is of " + std::to_string(count) +
                                           "; expected one split");
    }
    const auto [it, fresh] = byIndex.emplace(p.shard.index, &p);
    if (!fresh) {
      throw UsageError(p.dir.string(), "is shard " + p.summary.shard + ", as " +
                                           it->second->dir.string() +
                                           " is; expected each shard once");
    }
    const long long expected = shardRuns(p.shard, p.summary.runs);
    if (p.summary.interrupted || p.summary.rows != expected) {
      throw UsageError(p.dir.string(),
                       "shard " + p.summary.shard + " is unfinished: " +
                           std::to_string(p.summary.rows) + " of its " + std::to_string(expected) +
                           " runs; resume it with the same sweep command, then merge");
    }
  }
  std::string missing;
  for (long long i = 0; i < count; ++i) {
    if (!byIndex.count(i))
      missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(count);
  }
  if (!missing.empty()) {
    throw UsageError("merge", "shard" +
                                  std::string(missing.find(',') != std::string::npos ? "s " : " ") +
                                  missing + " of " + first.summary.scenario +
                                  "'s sweep missing; expected all " + std::to_string(count));
  }
  // The scenario the sweep varies, and its grid.
  const std::string scenarioText = readAll(first.dir / "scenario.json");
  for (const Part& p : parts) {
    if (readAll(p.dir / "scenario.json") != scenarioText) {
      throw UsageError(p.dir.string(), "scenario.json differs from " + first.dir.string() +
                                           "'s; expected shards of one sweep");
    }
  }
  const Scenario base =
      parseScenario(scenarioText, (first.dir / "scenario.json").string(), first.dir);
  std::vector<SweepVariable> vars;
  for (const auto& [name, values] : first.summary.vary) vars.push_back({name, values});
  const StudyGrid grid(base, vars);
  // Every row of every shard as findpath wrote it, and every run of the shard there: the
  // shard's report.json says how many, its sweep.csv must hold them.
  std::map<long long, std::string> lines;
  for (const Part& p : parts) {
    std::map<long long, std::string> rows;
    try {
      rows = readStudyRows(p.dir / "sweep.csv", grid, p.shard);
    } catch (const std::invalid_argument& e) {
      throw UsageError(p.dir.string(), "sweep.csv's " + std::string(e.what()));
    }
    for (long long run = p.shard.index; run < grid.runs(); run += p.shard.count) {
      if (!rows.count(run)) {
        throw UsageError(p.dir.string(),
                         "sweep.csv has no row for run " + std::to_string(run) + " (" +
                             std::to_string(rows.size()) + " rows of the shard's " +
                             std::to_string(shardRuns(p.shard, grid.runs())) +
                             " runs, though its report.json says " +
                             std::to_string(p.summary.rows) +
                             "); resume it with the same sweep command, then merge");
      }
    }
    lines.merge(rows);
  }
  const std::filesystem::path out(a.out);
  for (const Part& p : parts) {
    if (std::filesystem::weakly_canonical(p.dir) == std::filesystem::weakly_canonical(out))
      throw UsageError("--out", a.out + " is one of the shards; expected a folder of its own");
  }
  // A folder that holds another sweep is not overwritten (the same merge again may be).
  if (!a.restart && (std::filesystem::exists(out / "sweep.csv") ||
                     std::filesystem::exists(out / "report.json"))) {
    std::optional<SweepSummary> before;
    try {
      before = readSweepReport(out / "report.json");
    } catch (const OutputError&) {
    }
    if (!before || !before->shard.empty() || before->fingerprint != first.summary.fingerprint) {
      const std::string differs = before ? identity.differences(identityOf(*before)) : "";
      const std::string what =
          !before ? "files of no findpath sweep (its report.json is missing or not a sweep's)"
          : !before->shard.empty()
              ? "shard " + before->shard + " of a sweep"
              : "another sweep (" + (differs.empty() ? "another fingerprint" : differs) + ")";
      throw UsageError("--out", a.out + " holds " + what +
                                    "; expected a folder of its own, or --restart to replace it");
    }
  }
  prepareOutputDir(out);
  StudyFolder folder(out, grid, identity);
  folder.setScenarioText(scenarioText);
  folder.write(lines);
  if (!a.noPlots) folder.writeFigures(lines);
  if (!a.quiet) {
    std::cout << first.summary.scenario << ": merged " << count << " shards, " << lines.size()
              << " runs; wrote " << (out / "sweep.csv").string()
              << (a.noPlots ? "" : ", " + (out / "plots").string() + "/ and index.html") << "\n";
  }
  return kExitOk;
}

}  // namespace

Command addMerge(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Merge the shards of one sweep (sweep --shard I/N, a Slurm array) into the sweep.csv, "
      "report.json, plots and index.html one sweep on one machine writes, byte for byte. "
      "Refuses shards of different sweeps, and names a missing, repeated or unfinished one.");
  exitCodes(cmd,
            "0 merged; 2 bad input or usage: a shard missing, repeated, unfinished, cut or of "
            "another sweep, --out holding another sweep, or a file that cannot be written.");
  cmd->add_option("dirs", args->dirs,
                  "Shard folders, or folders holding shard-I-of-N folders (a sweep's --out)")
      ->required();
  cmd->add_option("--out", args->out, "The merged sweep's folder")->required();
  cmd->add_flag("--restart", args->restart,
                "Replace what --out holds (default: refuse a folder that holds another sweep)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  cmd->add_flag("--no-plots", args->noPlots, "Skip plots/ and index.html (they need gnuplot)");
  return {cmd, [args] { return merge(*args); }};
}

}  // namespace findpath
