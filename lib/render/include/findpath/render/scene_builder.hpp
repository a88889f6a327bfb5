// From a run to SceneViews: objects, targets, obstacles, trails, grid with ticks, labels and the
// overlay, at any time of the run; and the cameras that frame it.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "findpath/core/metrics.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"
#include "findpath/render/scene_view.hpp"

namespace findpath {

// A few dozen objects: a scene of more is a crowd. A crowd's frames show no names and no
// targets, short fading tails instead of whole trails, each object coloured by its progress to
// its target instead of by which it is, and are framed on where the objects go rather than on a
// grid's box; highlighted objects keep their names, targets and whole paths.
constexpr int kFewObjects = 40;
inline bool isCrowd(int objects) {
  return objects > kFewObjects;
}

// The most columns a name takes where it is drawn (a label, the overlay, an alert); a longer one
// is shortened around an ellipsis (report.json keeps it whole).
constexpr int kLabelColumns = 24;

// Which names a frame shows beside what it draws.
enum class Labels {
  Auto,     // all for a few dozen things, the objects' for a few dozen objects, else none
  All,      // objects, targets and obstacles
  Objects,  // objects only
  None,
};

struct SceneStyle {
  bool trails = true;  // the path travelled so far (a crowd: the last moments of it, fading)
  bool ghost = false;  // the whole path, faint
  bool labels = true;  // names beside what is drawn, as `names` says (L in the viewer)
  Labels names = Labels::Auto;
  // Ground grid and axes with tick labels; a crowd has a scale bar instead, since a grid's box
  // is larger than the crowd and would shrink it in the frame.
  bool grid = true;
  std::string engine;  // shown in the overlay
  // Objects whose path so far is drawn bold and named, in a colour of their own (a pick in the
  // viewer, the poster's few paths through a crowd). Indices outside the model are ignored.
  std::vector<int> highlight;
};

// A model's meshes (mesh obstacles, object models) put into a store, the renderer, and given back
// to it when this goes: hold it where the store outlives it.
class SceneMeshes {
 public:
  SceneMeshes(MeshStore& store, const Model& model);
  ~SceneMeshes();
  SceneMeshes(const SceneMeshes&) = delete;
  SceneMeshes& operator=(const SceneMeshes&) = delete;
  std::vector<MeshHandle> obstacles;  // by obstacle (invalid for a sphere)
  std::vector<MeshHandle> models;     // by model (Model::model)

 private:
  MeshStore& store_;
};

class SceneBuilder {
 public:
  // contacts may be null (an RK4 run). The references must outlive the builder.
  SceneBuilder(const Model& model, const Trajectory& trajectory, const Report& report,
               const std::vector<ContactEvent>* contacts, std::vector<ViewSpec> views,
               SceneStyle style);
  // Frames refer to these meshes from here on (without, they hold none).
  void useMeshes(const SceneMeshes& meshes);

  // The scene at time t (interpolated between samples), seen by `camera`.
  SceneView frame(double t, const CameraView& camera) const;
  // A live frame: positions now and trails from `live` (its last sample is now), the contacts
  // so far, the smallest clearance so far if known.
  SceneView liveFrame(const Trajectory& live, const std::vector<ContactEvent>& contacts,
                      std::optional<double> closestSoFar, const CameraView& camera) const;
  // The whole paths and the final state, like the paper's figures. A crowd's: the crowd at its
  // most compact (posterTime), with the whole paths of a few of its objects (posterPaths).
  SceneView poster(const CameraView& camera) const;
  // The sample time at which the objects are closest together (smallest mean squared distance
  // to their centroid).
  double posterTime() const;
  // The objects whose paths a crowd's poster shows, unless the style names some: the last to
  // arrive, then each the one whose start is farthest from those already chosen.
  std::vector<int> posterPaths() const;

  // A named camera: iso, top, front, side, orbit (turning once per 40 s of t), or a view the
  // scenario defines; framed from the scene's bounds. Throws std::invalid_argument naming the
  // choices for an unknown name.
  // aspect: image width / height, for the framing.
  CameraView camera(const std::string& name, double t = 0.0, double aspect = 16.0 / 9.0) const;
  std::vector<std::string> cameraNames() const;
  // The cameras a scenario with these views offers, and the check that `name` is one of them
  // (std::invalid_argument naming the choices): for a command to make before any work.
  static std::vector<std::string> cameraNames(const std::vector<ViewSpec>& views);
  static void requireCamera(const std::string& name, const std::vector<ViewSpec>& views);

  // Colour of object i (its target shares it).
  static Rgba objectColour(int i);
  // Colour of a crowd's object that has come this fraction of the way to its target (0 to 1).
  static Rgba progressColour(double progress);
  // Colour of the k-th highlighted object of a crowd: warm, apart from the progress colours.
  static Rgba highlightColour(int k);
  bool crowd() const { return isCrowd(model_.objectCount()); }

  // Trails and labels may be switched while showing.
  SceneStyle& style() { return style_; }

  // The names drawn otherwise because the font has no glyph for some of their letters, each as
  // '"NAME" (FIELD) as FALLBACK' (the fallback is the field: "objects[0]"): for a command to say
  // once. Empty when the font draws every name.
  const std::vector<std::string>& namesReplaced() const { return replaced_; }

 private:
  void addStatic(SceneView& v) const;
  SceneView compose(const Trajectory& trail, int last, const Points& x, double t,
                    std::optional<double> closest, const std::vector<ContactEvent>* contacts,
                    const CameraView& camera, const std::vector<int>& highlight,
                    bool wholePaths) const;
  CameraView fit(CameraView c, double aspect) const;
  void addGrid(SceneView& v) const;
  void addTails(SceneView& v, const Trajectory& trail, const Points& x, double t,
                const std::vector<Rgba>& colours) const;
  void addHighlights(SceneView& v, const Trajectory& trail, int last, const Points& x,
                     const std::vector<int>& highlight, bool wholePaths) const;
  bool showObjectLabels() const;
  bool showTargetLabels() const;
  bool showObstacleLabels() const;
  double progress(int i, const Eigen::Vector3d& x) const;
  // What labels and alerts show for a fixed antitarget (a target or an obstacle's sphere) and
  // for a name of a contact event.
  const std::string& fixedLabel(int k) const;
  const std::string& contactLabel(const std::string& name) const;

  const Model& model_;
  std::vector<MeshHandle> obstacleMeshes_, modelMeshes_;  // by obstacle, by model
  const Trajectory& tr_;
  const Report& report_;
  const std::vector<ContactEvent>* contacts_;
  std::vector<ViewSpec> views_;
  SceneStyle style_;
  Eigen::Vector3d lo_, hi_;                // bounds of everything drawn
  double spacing_ = 1.0, zSpacing_ = 1.0;  // grid spacing in x and y, tick spacing in z
  Eigen::Vector3d boxLo_, boxHi_;          // the grid's box: the bounds rounded out to ticks
  // What the cameras frame: the grid's box's corners; a crowd's positions over the run, its
  // targets and obstacles.
  std::vector<Eigen::Vector3d> framed_;
  // The names as drawn (the scenario's, by object, by target, by obstacle), and the replaced.
  std::string title_;
  std::vector<std::string> objectLabels_, targetLabels_, obstacleLabels_, replaced_;
  std::unordered_map<std::string, std::string> contactLabels_;
};

}  // namespace findpath
