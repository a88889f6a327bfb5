// findpath: the command-line tool.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"

namespace fp = findpath;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

// What every command that runs a scenario shares.
struct RunArgs {
  std::string scenario;
  std::string controller;
  std::string avoidance;
  std::string out;
  int sampleEvery = 1;
  int threads = 0;
  bool quiet = false;
};

void addRunOptions(CLI::App* cmd, RunArgs& a) {
  cmd->add_option("scenario", a.scenario, "Scenario file (JSON, schema 1; see README)")->required();
  cmd->add_option("--controller", a.controller,
                  "gradient: u = -dL/dx - K r, so L falls as proved (default);\n"
                  "paper: eq. (4)-(6) as printed. Overrides the scenario's choice.")
      ->check(CLI::IsMember({"gradient", "paper"}));
  cmd->add_option("--avoidance", a.avoidance,
                  "point: keep each object's centre out of what it avoids (the paper);\n"
                  "solid: keep the spheres apart. Overrides the scenario's choice.")
      ->check(CLI::IsMember({"point", "solid"}));
  cmd->add_option("--out", a.out, "Output folder (default: renders/<scenario name>/)");
  cmd->add_option("--sample-every", a.sampleEvery,
                  "Keep every K-th step in the trajectory (default 1: every step)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", a.threads,
                  "Controller threads for large scenes (default 0: all cores); results are "
                  "bit-identical for any value")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", a.quiet, "Print nothing but errors");
}

fp::Scenario loadWithOverrides(const RunArgs& a) {
  fp::Scenario sc = fp::loadScenario(a.scenario);
  if (a.controller == "gradient") sc.controller = fp::ControllerKind::Gradient;
  if (a.controller == "paper") sc.controller = fp::ControllerKind::Paper;
  if (a.avoidance == "point") sc.avoidance = fp::AvoidanceKind::Point;
  if (a.avoidance == "solid") sc.avoidance = fp::AvoidanceKind::Solid;
  return sc;
}

std::string num(double v, int precision = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

void printSummary(const fp::Model& m, const fp::Trajectory& tr, const fp::Report& rep,
                  double seconds) {
  std::cout << m.name() << ": rk4, " << fp::toString(m.controller()) << " controller, "
            << fp::toString(m.avoidance()) << " avoidance, " << fp::stepCount(m) << " steps of "
            << num(m.step()) << " s over " << num(m.duration()) << " s (" << num(seconds * 1e3, 3)
            << " ms)\n";
  for (const fp::ObjectResult& o : rep.objects) {
    std::cout << "  " << o.name << ": ";
    if (o.timeToTarget) {
      std::cout << "inside its target from t = " << num(*o.timeToTarget) << " s";
    } else {
      std::cout << "never inside its target";
    }
    std::cout << "; ends " << num(o.finalDistanceToTarget, 3) << " from the target centre\n";
  }
  auto clearance = [](const char* sense, const fp::Clearance& c) {
    std::cout << "  closest (" << sense << "): " << c.a << " to " << c.b << ", " << num(c.value)
              << " at t = " << num(c.t) << " s" << (c.value < 0 ? "  OVERLAP" : "") << "\n";
  };
  clearance("centre to surface", rep.pointClearance);
  clearance("surface to surface", rep.solidClearance);
  const fp::LiapunovSummary& l = rep.liapunov;
  std::cout << "  L: " << num(l.initial, 6) << " -> " << num(l.final, 3) << ", "
            << (l.monotone ? "never rose" : "ROSE by up to " + num(l.maxIncrease, 3))
            << "; certificate residual " << num(l.certificateResidual, 2) << "\n";
  if (!tr.failure.empty()) std::cout << "  FAILED: " << tr.failure << "\n";
}

int simulate(const RunArgs& a) {
  const fp::Scenario sc = loadWithOverrides(a);
  const fp::Model model = fp::buildModel(sc, std::filesystem::path(a.scenario).filename());
  const std::filesystem::path dir = a.out.empty() ? "renders/" + sc.name : a.out;
  fp::prepareOutputDir(dir);
  const auto start = std::chrono::steady_clock::now();
  const fp::Trajectory tr = fp::runRk4(model, {a.sampleEvery, a.threads});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const fp::Report rep = fp::analyse(model, tr);
  fp::writeFileAtomic(dir / "trajectory.csv", fp::trajectoryCsv(model, tr));
  fp::writeFileAtomic(dir / "report.json", fp::reportJson(model, tr, rep, {sc.name, "rk4"}));
  if (!a.quiet) {
    printSummary(model, tr, rep, seconds);
    std::cout << "wrote " << (dir / "trajectory.csv").string() << ", "
              << (dir / "report.json").string() << "\n";
  }
  if (!tr.failure.empty()) {
    std::cerr << "findpath: " << a.scenario << ": the run failed: " << tr.failure << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "findpath: n objects steered to their targets in 3D by Liapunov feedback controllers\n"
      "(Solving the Three-Dimensional Findpath Problem via Liapunov's Method).\n"
      "Exit codes: 0 success, 1 the run failed, 2 bad input or usage."};
  app.require_subcommand(1);
  RunArgs run;
  CLI::App* sim =
      app.add_subcommand("simulate",
                         "Integrate a scenario with RK4 (the paper's method); write trajectory.csv "
                         "and report.json");
  addRunOptions(sim, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (sim->parsed()) return simulate(run);
  } catch (const fp::ScenarioError& e) {
    std::cerr << "findpath: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const fp::OutputError& e) {
    std::cerr << "findpath: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitBadInput;
}
