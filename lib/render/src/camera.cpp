#include "findpath/render/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace findpath {

namespace {

Eigen::Matrix4d lookAt(const CameraView& c) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  const Eigen::Vector3d s = f.cross(c.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.row(0) << s.transpose(), -s.dot(c.eye);
  m.row(1) << u.transpose(), -u.dot(c.eye);
  m.row(2) << -f.transpose(), f.dot(c.eye);
  return m;
}

Eigen::Matrix4d perspective(const CameraView& c, double aspect) {
  const double dist = (c.target - c.eye).norm();
  const double n = std::max(1e-3, 0.01 * dist), far = 50.0 * dist;
  const double t = 1.0 / std::tan(0.5 * c.fovY * M_PI / 180.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = -(far + n) / (far - n);
  m(2, 3) = -2.0 * far * n / (far - n);
  m(3, 2) = -1.0;
  return m;
}

}  // namespace

Eigen::Matrix4d viewProjection(const CameraView& c, int w, int h) {
  return perspective(c, static_cast<double>(w) / h) * lookAt(c);
}

bool project(const CameraView& camera, int width, int height, const Eigen::Vector3d& p, double& x,
             double& y) {
  return project(viewProjection(camera, width, height), width, height, p, x, y);
}

bool project(const Eigen::Matrix4d& viewProjection, int width, int height, const Eigen::Vector3d& p,
             double& x, double& y) {
  const Eigen::Vector4d c = viewProjection * p.homogeneous();
  if (c(3) <= 0) return false;
  x = (c(0) / c(3) * 0.5 + 0.5) * width;
  y = (0.5 - c(1) / c(3) * 0.5) * height;
  return true;
}

double pixelsPerUnit(const CameraView& camera, int height, double distance) {
  return 0.5 * height / std::tan(0.5 * camera.fovY * M_PI / 180.0) / std::max(distance, 1e-30);
}

}  // namespace findpath
