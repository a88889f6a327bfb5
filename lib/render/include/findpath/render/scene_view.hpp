// A plain description of one frame: what to draw and from where. Built from a run by
// scene_builder, drawn by Renderer; knows nothing of GL, Bullet or the engines.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "findpath/core/mesh.hpp"

namespace findpath {

using Rgba = Eigen::Vector4f;  // linear 0..1, alpha 1 = opaque

struct CameraView {
  Eigen::Vector3d eye = Eigen::Vector3d(0, -10, 5);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fovY = 40.0;  // vertical field of view, degrees
};

struct SphereItem {
  Eigen::Vector3d center;
  double radius = 1.0;
  Rgba colour;  // alpha < 1: drawn translucent, after the opaque ones
};

// A mesh held where it is drawn (the renderer's GPU), by the handle that store gave for it, in
// the way of Jolt's CreateTriangleBatch: the scene refers to the handle, never to an address.
struct MeshHandle {
  std::uint64_t id = 0;  // 0: none
  bool valid() const { return id != 0; }
};

// Where meshes go to be drawn. A handle stays valid until destroyMesh or the store's end.
class MeshStore {
 public:
  virtual ~MeshStore() = default;
  virtual MeshHandle createMesh(const MeshData& mesh) = 0;
  virtual void destroyMesh(MeshHandle handle) = 0;
};

// A triangle mesh drawn lit in one colour, through a transform (scene units).
struct MeshItem {
  MeshHandle mesh;
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  Rgba colour;
};

// A polyline of constant width in pixels (trails, grid lines, axes).
struct LineItem {
  std::vector<Eigen::Vector3f> points;
  Rgba colour;
  float width = 2.0f;  // pixels at 720 lines of height; scaled with the image
  // Alpha rises from 0 at the first point to the colour's at the last: a tail that fades out
  // behind a moving object.
  bool fade = false;
  // Drawn over everything else, not hidden by what stands in front of it: a path to be followed
  // through a crowd.
  bool onTop = false;
};

// Text anchored at a point of the scene, offset in pixels. Where labels would overlap, the one
// of higher priority is drawn and the other left out, so that text never piles up unreadably.
struct LabelItem {
  Eigen::Vector3d anchor;
  std::string text;
  Rgba colour;
  float dx = 0.0f, dy = 0.0f;
  int priority = 0;    // contacts 4, objects 3, targets 2, obstacles 1, axes and ticks 0
  bool boxed = false;  // on a light box, to be read over a crowd
};

// What the colours of the objects mean, drawn as a bar of steps in the bottom-left corner.
struct ColourBar {
  std::string title;
  std::vector<Rgba> colours;  // from the low end to the high one; empty: no bar
  std::string low, high;      // the ends' labels
};

struct SceneView {
  CameraView camera;
  Rgba background = Rgba(1.0f, 1.0f, 1.0f, 1.0f);
  std::vector<SphereItem> spheres;
  std::vector<MeshItem> meshes;
  std::vector<LineItem> lines;
  std::vector<LabelItem> labels;
  std::vector<std::string> overlay;  // lines of text in the top-left corner
  Rgba overlayColour = Rgba(0.1f, 0.1f, 0.1f, 1.0f);
  std::string alert;  // drawn large in red in the top-right corner when not empty
  ColourBar colourBar;
  // A bar this many scene units long, as long as that length shows at the depth of the camera's
  // target, labelled, in the bottom-right corner (0: none).
  double scaleBar = 0.0;
};

}  // namespace findpath
