// Uniform grids of cubic cells, for the neighbours a local L or a clearance needs: never a scan
// of all pairs. Both are deterministic: candidates come in a fixed order for given positions.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "findpath/core/model.hpp"

namespace findpath {

// Points binned into cells, rebuilt from their positions (a counting sort, O(n)). Everything
// within one cell size of a point lies in the 27 cells around its own.
class CellGrid {
 public:
  // cell: the cell size; it is enlarged where the points' box would need more than about
  // 4 n + 4096 cells (a grid that large would cost more than it saves).
  void build(const Points& x, double cell);
  // Sorted position s -> index of the point; points of one cell are contiguous, in index order.
  const std::vector<int>& order() const { return order_; }
  // Ranges [begin, end) of sorted positions of the cells around point i (up to 9 runs of 3 cells
  // each, one per neighbouring row of cells).
  void neighbourRuns(int i, std::vector<std::pair<int, int>>& runs) const;
  double cell() const { return cell_; }

 private:
  double cell_ = 1.0;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<int> cellOf_;  // per point
  std::vector<int> start_;   // per cell, + 1: where its points start in order_
  std::vector<int> order_;
};

// Fixed spheres (centre, radius), each entered in every cell its sphere grown by `reach` touches:
// the spheres within `reach` of a point (surface to point) are all among its own cell's.
class SphereGrid {
 public:
  void build(const Points& centre, const Eigen::VectorXd& radius, double reach);
  // The spheres (indices, ascending) entered in the cell of p; empty outside the grid.
  const int* candidates(const Eigen::Vector3d& p, int& count) const;
  bool empty() const { return count_ == 0; }

 private:
  double cell_ = 1.0;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> start_, entries_;
  int count_ = 0;
};

}  // namespace findpath
