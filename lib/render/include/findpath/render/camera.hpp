// A camera's projection as plain maths: what the renderer draws with and what the scene builder
// frames with, so that neither needs the other.
#pragma once

#include <Eigen/Core>

#include "findpath/render/scene_view.hpp"

namespace findpath {

// The camera's world-to-clip matrix for an image of width x height pixels (OpenGL conventions).
Eigen::Matrix4d viewProjection(const CameraView& camera, int width, int height);

// Pixel coordinates (x right, y down) where the camera projects p in such an image; false if p
// is behind the camera.
bool project(const CameraView& camera, int width, int height, const Eigen::Vector3d& p, double& x,
             double& y);
// The same through a viewProjection made once, for many points.
bool project(const Eigen::Matrix4d& viewProjection, int width, int height, const Eigen::Vector3d& p,
             double& x, double& y);

// Pixels a length of one scene unit spans, seen from `distance` straight ahead, in an image of
// this height.
double pixelsPerUnit(const CameraView& camera, int height, double distance);

}  // namespace findpath
