// Plain scenario data: what a scenario file says, nothing that keeps a loader alive.
#pragma once

#include <Eigen/Core>
#include <stdexcept>

#include <string>
#include <vector>
#include "findpath/core/mesh.hpp"

namespace findpath {

// Which form of the controller steers the objects.
enum class ControllerKind {
  // u_i = -dL/dx_i - K_i r_i exactly, so that dL/dt = -sum r_i^T K_i r_i (the default).
  Gradient,
  // Eq. (4)-(6) as printed; its last sum has the opposite sign of -dL/dx_i.
  Paper,
};

// What the avoidance terms of eq. (3) keep apart.
enum class AvoidanceKind {
  // The paper: W_ij uses rp_j and V_ij uses rap_j, so only the centre of A_i is kept out.
  Point,
  // W_ij uses rp_j + rap_i and V_ij uses rap_i + rap_j, so the spheres themselves stay apart.
  Solid,
};

// How system (2) is integrated.
enum class IntegratorKind {
  // Classical RK4 at the scenario's fixed step (the paper's method; the default).
  Rk4,
  // Dormand-Prince 5(4) with error control, landing on the scenario's step grid, and a guard of
  // the certificate: a step on which L rises (beyond rounding) or the state leaves D(L) is
  // rejected and taken again, smaller.
  Adaptive,
};

// A sphere, or a triangle mesh (then center and radius are left 0 and `mesh` holds it, already
// moved into place), that every object must not enter.
struct ObstacleSpec {
  std::string name;                                  // unique among objects, targets and obstacles
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // sphere: centre, scene units
  double radius = 0.0;                               // sphere: radius, scene units, > 0
  // Mesh obstacles: the file (as written in the scenario; empty for a mesh that came from
  // elsewhere, such as a Bullet world), its transform, the loaded triangles in scene
  // coordinates, and the largest sphere of the cover the controller avoids.
  std::string meshFile;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // scene units
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();  // degrees about x, then y, then z
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  double coverRadius = 0.5;  // scene units, > 0
  MeshData mesh;
  bool isMesh() const { return !mesh.empty(); }
  static ObstacleSpec sphere(std::string name, const Eigen::Vector3d& center, double radius) {
    ObstacleSpec o;
    o.name = std::move(name);
    o.center = center;
    o.radius = radius;
    return o;
  }
  bool operator==(const ObstacleSpec&) const = default;
};

// The target T_i of one object: a sphere around the point it is steered to.
struct TargetSpec {
  std::string name;                                  // unique; "T<k>" for the k-th object
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // (p_i1, p_i2, p_i3), scene units
  double radius = 0.0;                               // rp_i, scene units, > 0
  bool operator==(const TargetSpec&) const = default;
};

// One moving object A_i of system (2).
struct ObjectSpec {
  std::string name;                                    // unique, e.g. "A1"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // (x_i, y_i, z_i) at t = 0, scene units
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // (r_i, s_i, t_i) at t = 0, units/s
  double radius = 0.0;                                 // rap_i, scene units, > 0
  double mass = 1.0;  // mass of the rigid body (physics engine only), > 0
  TargetSpec target;  // T_i
  Eigen::Vector3d convergence = Eigen::Vector3d::Ones();  // (rho_i, gamma_i, upsilon_i), 1/s, > 0
  std::string modelFile;  // a mesh drawn in place of the sphere (rendering only)
  MeshData model;         // that mesh, centred, largest half-extent scaled to 1
  // Limits of this object's vehicle, overriding the scenario's (0: the scenario's): its top speed
  // |r_i| (scene units per second) and its largest |u_i| (scene units per second squared).
  double maxSpeed = 0.0;
  double maxAcceleration = 0.0;
  bool operator==(const ObjectSpec&) const = default;
};

// A per-pair override of a control parameter: alpha_ij (object avoids a target or obstacle)
// or beta_ij (object avoids another object).
struct PairOverride {
  enum class Parameter { Alpha, Beta };
  Parameter parameter = Parameter::Alpha;
  std::string object;  // name of A_i
  std::string
      avoid;  // name of an obstacle, another object's target (alpha) or another object (beta)
  double value = 0.0;  // the parameter, >= 0; 0 turns that avoidance off
  bool operator==(const PairOverride&) const = default;
};

// A camera a scenario defines for rendering, besides the named ones (iso, top, front, side, orbit).
struct ViewSpec {
  std::string name;
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();     // camera position, scene units
  Eigen::Vector3d lookAt = Eigen::Vector3d::Zero();  // the point at the image centre, scene units
  double fov = 40.0;                                 // vertical field of view, degrees, in (0, 180)
  bool operator==(const ViewSpec&) const = default;
};

// A whole scenario, schema version 1.
struct Scenario {
  std::string name;                     // short name, used for output folders
  std::string description;              // free text, may be empty
  double duration = 0.0;                // simulated time span [0, duration], seconds, > 0
  double step = 0.0;                    // fixed RK4 step h, seconds, 0 < h <= duration
  double alpha = 0.0;                   // default alpha_ij of eq. (3), >= 0
  double beta = 0.0;                    // default beta_ij of eq. (3), >= 0
  std::vector<ObjectSpec> objects;      // A_1 ... A_n, n >= 1
  std::vector<ObstacleSpec> obstacles;  // extra fixed antitargets of every object
  std::vector<PairOverride> pairs;      // per-pair overrides of alpha and beta, in file order
  ControllerKind controller = ControllerKind::Gradient;
  AvoidanceKind avoidance = AvoidanceKind::Point;
  std::vector<ViewSpec> views;  // cameras for rendering (optional)
  // The other objects' targets are fixed antitargets of each object (the paper). false: they are
  // not (a swap, where objects pass through each other's targets); pair overrides may still
  // name some.
  bool targetsAvoided = true;
  // 0: the paper's global L (every pair interacts). > 0: the local L of liapunov.hpp, whose
  // avoidance terms vanish, with their derivatives, where two surfaces are more than this far
  // apart (scene units); neighbours then come from a grid, at O(n).
  double interactionRange = 0.0;
  IntegratorKind integrator = IntegratorKind::Rk4;
  // 0: off (the paper). > 0: the gain of gyroscopic steering (controller.hpp), a force
  // perpendicular to each object's velocity that turns it aside without changing dL/dt (1/s).
  double gyroscopic = 0.0;
  // Limits of every object's vehicle where it sets none of its own (0: none): the top speed
  // |r_i|, scene units per second, and the largest |u_i|, scene units per second squared. Held by
  // the construction of limits.hpp, in every engine.
  double maxSpeed = 0.0;
  double maxAcceleration = 0.0;
  // Field by field, numbers exactly: what a scenario file reads back as equals what was written.
  bool operator==(const Scenario&) const = default;
};

// A scenario that cannot be run: where (file, field as a JSON path) and what was expected.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string field, std::string message);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }
  // The same error, attributed to a file.
  ScenarioError inFile(const std::string& file) const;

 private:
  std::string file_, field_, message_;
};

const char* toString(ControllerKind kind);
const char* toString(AvoidanceKind kind);
const char* toString(IntegratorKind kind);

}  // namespace findpath
