// The one run pipeline every command uses: load the scenario, apply the command line's
// overrides, compile the Model once, run the engines (the RK4 reference, and Bullet as the
// judge), analyse, and write the run's files and page. A command is these steps in order, plus
// what is its own (a summary, frames, a sweep's grid).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "cli.hpp"
#include "findpath/core/engine.hpp"
#include "findpath/core/integrator.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/thread_pool.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"
#include "findpath/io/trajectory_file.hpp"
#include "findpath/media/replay.hpp"
#include "findpath/render/scene_builder.hpp"
#include "progress.hpp"

namespace findpath {

// 1, 2. The scenario file with the command line's --controller and --avoidance applied.
Scenario loadScenarioWith(const RunOptions& options);
void applyOverrides(Scenario& scenario, const std::string& controller,
                    const std::string& avoidance);

// 3. The Model of the run, compiled once with the memory this machine has; the one place where
// the core's refusals (ScenarioError, MemoryError) get the name of the file they concern.
Model compileModel(const Scenario& scenario, const std::string& file);

// Says once, on standard error, which names a picture draws by their field because the font
// has no glyph for some of their letters (SceneBuilder::namesReplaced), the first few of them.
void noteReplacedNames(const std::string& command, const std::string& file,
                       const std::vector<std::string>& replaced);

enum class EngineKind { Rk4, Bullet };
const char* toString(EngineKind engine);

// What the engines are to do.
struct EngineOptions {
  EngineKind engine = EngineKind::Rk4;  // whose trajectory the run reports
  bool judge = false;                   // run Bullet beside an RK4 run as well (its contacts)
  double physicsStep = 0.0;             // Bullet's substep, s; 0 = automatic
  bool contactResponse = false;
  bool clearanceQueries = true;  // Bullet's closest distances at every sample
  int sampleEvery = 1;           // of what is written or kept: every K-th step and the last
  // Samples kept in memory, every keepEvery-th step (0: none; a render keeps about one a frame).
  int keepEvery = 0;
  // The sample loop's stop flag (a signal: the run ends after the step under way).
  LoopOptions loop;
  // Where the run's progress is shown (null: nowhere).
  RunProgress* progress = nullptr;
  bool bullet() const { return engine == EngineKind::Bullet || judge; }
};

// What would need less memory, in the words of a command's options.
enum class MemoryRemedy { None, SampleEvery, Jobs };

// Refuses up front, before anything is written, what the run cannot do: a --physics-step that
// does not divide the scenario's step (UsageError), or trajectories that would not fit in memory
// (MemoryError naming `file`, with the option that would help). parallelRuns: how many such runs
// a command holds at once.
void checkRun(const Model& model, const EngineOptions& options, const std::string& file,
              MemoryRemedy remedy = MemoryRemedy::None, int parallelRuns = 1);

// 4, 5. The engines' runs and what they achieved. Where Bullet judges, it steps beside findpath's
// own integration (RK4 or adaptive) in lockstep, one scenario step at a time, so that nothing
// of either run has to be held to compare them.
struct RunResult {
  EngineKind engine = EngineKind::Rk4;
  Trajectory trajectory;                 // the kept samples (EngineOptions::keepEvery)
  std::string failure;                   // the reported engine's, empty if it reached its end
  StepFailure failed;                    // the same, whole: its kind, objects and time
  bool interrupted = false;              // a signal ended the run before its end
  double end = 0.0;                      // the time the reported run reached, seconds
  Report report;                         // what the reported engine's run achieved, every step
  std::optional<Validation> validation;  // Bullet's verdict, where Bullet ran
  // Why the engine beside the reported one (the judge, or the RK4 reference of a Bullet run)
  // stopped early, and when: the deviation between the two covers only that far.
  std::string judgeFailure;
  StepFailure judgeFailed;
  double judgeEnd = 0.0;
  IntegrationStats integration;  // what the integrator did
  long long samples = 0;         // samples written (sampleEvery)
  double seconds = 0.0;          // wall time of the engines
};
// `sinks` see every step of the reported engine (a trajectory file, say).
RunResult runEngines(const Model& model, const EngineOptions& options, ThreadPool* pool,
                     std::vector<StepObserver*> sinks = {});

// 6. The run's files: its trajectory, streamed as it ran (writeRunFiles' caller opens it with
// openTrajectory), and DIR/report.json; DIR/plots/ with DIR/index.html, which shows the poster
// and the video only where this run made them.
std::filesystem::path outputDir(const std::string& out, const std::string& scenarioName,
                                const std::string& suffix = "");
// "csv", "npy", "none" or "auto" (CSV up to a million rows, else npy) to a format; checks that
// the disk has room for it (OutputError).
TrajectoryFormat trajectoryFormat(const std::string& choice, const Model& model, int sampleEvery,
                                  const std::filesystem::path& dir);
// DIR/report.json's text: the run's report, and where Bullet reported the run its validation.
std::string runReportJson(const Model& model, const RunResult& run, TrajectoryFormat format,
                          bool interrupted = false);
void writeRunFiles(const std::filesystem::path& dir, const Model& model, const RunResult& run,
                   TrajectoryFormat format, bool interrupted = false);
struct PageMedia {
  std::filesystem::path poster, video;  // empty: none made by this run
  // render's cameras and its poster's, for the page's 3D replay (empty: framed from the
  // trajectory file, as render would frame them).
  std::vector<ReplayCamera> cameras;
  std::optional<ReplayPoster> replayPoster;
  std::vector<ViewSpec> views;  // the scenario's own cameras, for the framing above
};
// The replay's presets as render frames them (iso, top, front, side, the scenario's views) at
// this aspect (width / height).
std::vector<ReplayCamera> replayCameras(const SceneBuilder& scene, double aspect);
struct Verdict;
// DIR made ready for a run (prepareOutputDir), the files a run writes there refused where they
// are folders (OutputError, before anything runs: the run could not replace them at its end),
// and what an earlier run left there removed (report.json, the trajectory in either format,
// index.html and the plots), so that the folder never shows one run's report beside another's
// figures, even when this one is interrupted or skips its plots. A file of one of those names
// that findpath did not write (a page without findpath's title, say) is left alone: the .npy
// files and the plots are removed only where DIR's report.json is findpath's. What a plots/
// linked elsewhere holds is never touched. `plots`: the run draws them
// (DIR/plots must then be no file).
void prepareRunFolder(const std::filesystem::path& dir, bool plots);
// prepareRunFolder's refusals alone, for a command that checks every folder before any runs.
void checkRunFolder(const std::filesystem::path& dir, bool plots);
// The engines with the samples streamed to DIR's trajectory file(s) as they come.
RunResult runRecorded(const Model& model, const EngineOptions& options, ThreadPool* pool,
                      const std::filesystem::path& dir, TrajectoryFormat format);

// Returns false (after a warning on standard error) if the plots could not be drawn: the page is
// written all the same and says why. The run's outcome, not the plots, sets the exit code.
bool writeRunPage(const std::filesystem::path& dir, const Model& model, const RunResult& run,
                  const Verdict& verdict, const PageMedia& media = {});

}  // namespace findpath
