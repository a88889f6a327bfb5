// Benchmarks: the whole Example 1 run and the controller's throughput in pair terms per second.
#include <benchmark/benchmark.h>

#include "findpath/core/integrator.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/data.hpp"
#include "findpath/core/spatial.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/platform/context.hpp"
#include "findpath/render/renderer.hpp"
#include "findpath/render/scene_builder.hpp"

#include <cstdlib>
#include <filesystem>
#include <string>

namespace fp = findpath;

namespace {

const fp::Model& example1() {
  static const fp::Model model(
      fp::loadScenario(FINDPATH_SOURCE_DIR "/assets/scenarios/example1.json"));
  return model;
}

// 4000 RK4 steps of Example 1 with every sample kept, as `findpath simulate` runs them.
void example1Run(benchmark::State& state) {
  for (auto _ : state) {
    fp::Trajectory tr = fp::runRk4(example1(), {1});
    benchmark::DoNotOptimize(tr.position(tr.samples() - 1).data());
  }
}
BENCHMARK(example1Run)->Unit(benchmark::kMillisecond);

// The run plus its report (clearances, L at every sample, the certificate).
void example1RunAndReport(benchmark::State& state) {
  for (auto _ : state) {
    fp::Trajectory tr = fp::runRk4(example1(), {1});
    fp::Report rep = fp::analyse(example1(), tr);
    benchmark::DoNotOptimize(rep.liapunov.final);
  }
}
BENCHMARK(example1RunAndReport)->Unit(benchmark::kMillisecond);

// What one evaluation of `findpath tune` (or one run of a sweep) does for Example 1: the RK4 run
// with its report, and Bullet judging the same scenario (contacts after every substep).
void tuneEvaluationExample1(benchmark::State& state) {
  const fp::Model& model = example1();
  fp::BulletOptions opt;
  opt.clearanceQueries = false;
  for (auto _ : state) {
    fp::Trajectory tr = fp::runRk4(model, {1});
    fp::Report rep = fp::analyse(model, tr);
    fp::BulletSession judge(model, opt);
    for (int s = 1; s <= fp::stepCount(model); ++s) {
      if (const std::string failure = judge.advanceTo(fp::gridTime(model, s)).what; !failure.empty()) {
        state.SkipWithError(failure.c_str());
        break;
      }
    }
    benchmark::DoNotOptimize(rep.liapunov.final);
    benchmark::DoNotOptimize(judge.contacts().size());
  }
}
BENCHMARK(tuneEvaluationExample1)->Unit(benchmark::kMillisecond);

// The timed loop of the controller benchmarks: one evaluation of the model's start a
// iteration on `threads` threads; returns the pair terms of a call.
long long timedCalls(benchmark::State& state, const fp::Model& model, int threads) {
  fp::ThreadPool pool(threads);
  fp::Data data(model, &pool);
  fp::Points u;
  long long perCall = 0;
  for (auto _ : state) {
    perCall =
        data.evaluate(model.initialState().position, model.initialState().velocity, u).pairTerms;
    benchmark::DoNotOptimize(u.data());
  }
  return perCall;
}

// One controller call on a generated scene of n objects (no extra obstacles): n(n-1) moving and
// n(n-1) fixed pair terms. Arguments: n, threads, avoidance (0 point, 1 solid).
void controllerThroughput(benchmark::State& state) {
  fp::Scenario sc = fp::latticeScenario(static_cast<int>(state.range(0)), 0, 7);
  sc.avoidance = state.range(2) ? fp::AvoidanceKind::Solid : fp::AvoidanceKind::Point;
  const fp::Model model(sc);
  const int threads = static_cast<int>(state.range(1));
  const double terms = static_cast<double>(timedCalls(state, model, threads)) * state.iterations();
  state.counters["pair_terms/s"] = benchmark::Counter(terms, benchmark::Counter::kIsRate);
  state.counters["per_core"] = benchmark::Counter(terms / threads, benchmark::Counter::kIsRate);
}
BENCHMARK(controllerThroughput)
    ->ArgNames({"n", "threads", "solid"})
    ->ArgsProduct({{3, 10, 100, 1000, 2000}, {1}, {0, 1}})
    ->Args({400, 2, 0})
    ->Args({1000, 2, 0})
    ->Args({2000, 2, 0})
    ->Args({2000, 2, 1})
    ->UseRealTime();

// A swarm of n objects at random points of a box (spacing about 8 radii, the default of
// `findpath generate random`) with the local L of range 8 radii: a crowd such as a swap meets.
fp::Model swarm(int n) {
  fp::SwarmSpec spec;
  spec.count = n;
  fp::Scenario sc = fp::randomSwarm(spec);
  sc.integrator = fp::IntegratorKind::Rk4;
  sc.duration = 1e6;  // never the end, however many iterations
  return fp::Model(sc);
}

// One call of the local controller. The positions do not move, so the neighbour lists built at the
// first call are kept and each call only refreshes their records (rk4StepLocal pays the builds).
// Arguments: n, threads. pair_terms: the neighbour list entries (within reach plus the skin),
// where the global L would take about n^2 terms.
void controllerLocal(benchmark::State& state) {
  const fp::Model model = swarm(static_cast<int>(state.range(0)));
  const double terms =
      static_cast<double>(timedCalls(state, model, static_cast<int>(state.range(1))));
  state.counters["terms/call"] = terms;
  state.counters["calls/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["pair_terms/s"] =
      benchmark::Counter(terms * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(controllerLocal)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{1000, 10000}, {1, 2}})
    ->UseRealTime();

// One build of the local L's neighbour lists (the grid, the sorted records, the lists of pairs
// within reach plus the least skin), as a run rebuilds them every few calls. Arguments: n,
// threads. entries: the pairs listed.
void neighbourListBuild(benchmark::State& state) {
  const fp::Model model = swarm(static_cast<int>(state.range(0)));
  const int threads = static_cast<int>(state.range(1));
  fp::ThreadPool pool(threads);
  const double reach = model.interactionRange();
  const double skin = 0.15 * (reach + 2.0 * model.objectRadius().maxCoeff());
  long long entries = 0;
  for (auto _ : state) {
    fp::NeighbourLists lists(reach, skin);
    lists.update(model.initialState().position, model.objectRadius(), &pool, threads);
    entries = lists.entries();
    benchmark::DoNotOptimize(entries);
  }
  state.counters["entries"] = static_cast<double>(entries);
}
BENCHMARK(neighbourListBuild)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{10000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One RK4 step (four controller calls and the stage arithmetic) of the swarm with the local L,
// as `simulate` takes it. Arguments: n, threads. Goal at n = 10000 on 2 threads: 2 ms.
void rk4StepLocal(benchmark::State& state) {
  const fp::Model model = swarm(static_cast<int>(state.range(0)));
  fp::ThreadPool pool(static_cast<int>(state.range(1)));
  fp::Integrator integrator(model, &pool);
  int s = 0;
  for (auto _ : state) {
    const std::string failure = integrator.advanceTo(fp::gridTime(model, ++s)).what;
    if (!failure.empty()) {
      state.SkipWithError(failure.c_str());
      return;
    }
  }
}
BENCHMARK(rk4StepLocal)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{1000, 10000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Bullet substeps per second: the steered world with the contact monitor after every substep,
// at the automatic substep (no body moves more than 10% of the smallest radius per substep).
// Argument: n (3 = Example 1, 40 s; else the random swarm with the local L, 0.1 s, on 2
// threads). The world's set-up is not timed.
void bulletSubsteps(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  fp::Scenario sc;
  if (n == 3) {
    sc = fp::loadScenario(FINDPATH_SOURCE_DIR "/assets/scenarios/example1.json");
  } else {
    fp::SwarmSpec spec;
    spec.count = n;
    sc = fp::randomSwarm(spec);
    sc.duration = 0.1;
  }
  const fp::Model model(sc);
  fp::ThreadPool pool(2);
  fp::BulletOptions opt;
  opt.clearanceQueries = false;
  opt.pool = &pool;
  long long substeps = 0;
  for (auto _ : state) {
    // The world and the steering are built outside the timing: substeps only.
    state.PauseTiming();
    auto session = std::make_unique<fp::BulletSession>(model, opt);
    state.ResumeTiming();
    const long steps = fp::stepCount(model);
    for (long k = 1; k <= steps; ++k) {
      if (const fp::StepFailure f = session->advanceTo(k * model.step())) {
        state.SkipWithError(f.what.c_str());
        return;
      }
    }
    substeps += session->substeps();
    state.counters["physics_step"] = session->bound().physicsStep;
    state.PauseTiming();
    session.reset();
    state.ResumeTiming();
  }
  state.counters["substeps/s"] =
      benchmark::Counter(static_cast<double>(substeps), benchmark::Counter::kIsRate);
}
BENCHMARK(bulletSubsteps)
    ->ArgName("n")
    ->Arg(3)
    ->Arg(1000)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Frames of a run at 1280x720 drawn and read back from its iso camera, walking through the run
// at 30 frames per second of simulated time, every `stride`-th frame, round and round.
void drawFrames(benchmark::State& state, const fp::Model& model, const fp::Trajectory& tr,
                const char* gl, int stride = 1) {
  const fp::Report rep = fp::analyse(model, tr);
  const fp::SceneBuilder scene(model, tr, rep, nullptr, {}, {});
  std::unique_ptr<fp::GlContext> ctx;
  try {
    ctx = fp::makeHeadlessContext(gl);
  } catch (const fp::ContextError& e) {
    state.SkipWithError(e.what());
    return;
  }
  fp::Renderer renderer([&](const char* name) { return ctx->proc(name); }, 1280, 720);
  const fp::CameraView camera = scene.camera("iso");
  const int frames = static_cast<int>(model.duration() * 30.0);
  int k = 0;
  for (auto _ : state) {
    renderer.draw(scene.frame((stride * k++ % frames) / 30.0, camera));
    benchmark::DoNotOptimize(renderer.readBack().rgb.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
}

// Arguments: egl (0 OSMesa, 1 EGL surfaceless), n (3 = Example 1, else the random swarm's first
// 2 s).
void renderFrames(benchmark::State& state) {
  const int n = static_cast<int>(state.range(1));
  fp::Model model = example1();
  if (n != 3) {
    fp::SwarmSpec spec;
    spec.count = n;
    fp::Scenario sc = fp::randomSwarm(spec);
    sc.duration = 2.0;
    model = fp::Model(sc);
  }
  fp::ThreadPool pool(2);
  drawFrames(state, model, fp::runRk4(model, {1, &pool}), state.range(0) ? "egl" : "osmesa");
}
BENCHMARK(renderFrames)
    ->ArgNames({"egl", "n"})
    ->Args({0, 3})
    ->Args({1, 3})
    ->Args({0, 10000})
    ->Args({1, 10000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The antipodal swap, as `findpath render` draws it: the 800 swap's first 20 s with every step
// kept, or 6 s of a 10,000 swap with every third (as render keeps them), every 7th frame so
// that a short measurement sees the whole of it (the rush in, the crush, the way out).
// Arguments: n (800 or 10,000).
void renderSwap(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  fp::SwarmSpec spec;
  spec.count = n;
  fp::Scenario sc = fp::sphereSwap(spec);
  sc.duration = n <= 800 ? 20.0 : 6.0;
  const fp::Model model(sc);
  fp::ThreadPool pool(2);
  drawFrames(state, model, fp::runRk4(model, {n <= 800 ? 1 : 3, &pool}), "osmesa", 7);
}
BENCHMARK(renderSwap)
    ->ArgName("n")
    ->Arg(800)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The whole Example 1 job as a user runs it: Bullet, 1200 frames at 1280x720 to PNG, the H.264
// video and the poster (`findpath render assets/scenarios/example1.json`).
void renderJobExample1(benchmark::State& state) {
  const auto out = std::filesystem::temp_directory_path() / "findpath_bench_render";
  const std::string cmd = std::string("'") + FINDPATH_EXE +
                          "' render '" FINDPATH_SOURCE_DIR
                          "/assets/scenarios/example1.json' -q --out '" +
                          out.string() + "'";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError("findpath render failed");
      return;
    }
  }
  std::filesystem::remove_all(out);
}
BENCHMARK(renderJobExample1)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
