#include "findpath/core/spatial.hpp"

#include <algorithm>
#include <cmath>

namespace findpath {

namespace {

// A cell size no smaller than `cell` for which the box [lo, hi] has at most `most` cells.
double fitCell(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell, double most) {
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-9));
  for (;;) {
    const double cells = std::ceil(extent(0) / cell + 1) * std::ceil(extent(1) / cell + 1) *
                         std::ceil(extent(2) / cell + 1);
    if (cells <= most) return cell;
    cell *= std::cbrt(cells / most) * 1.01;
  }
}

}  // namespace

void CellGrid::build(const Points& x, double cell) {
  const int n = static_cast<int>(x.rows());
  lo_ = x.colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = x.colwise().maxCoeff().transpose();
  cell_ = fitCell(lo_, hi, cell, 4.0 * n + 4096);
  nx_ = static_cast<int>((hi(0) - lo_(0)) / cell_) + 1;
  ny_ = static_cast<int>((hi(1) - lo_(1)) / cell_) + 1;
  nz_ = static_cast<int>((hi(2) - lo_(2)) / cell_) + 1;
  const int cells = nx_ * ny_ * nz_;
  cellOf_.resize(n);
  start_.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int ix = std::min(nx_ - 1, static_cast<int>((x(i, 0) - lo_(0)) / cell_));
    const int iy = std::min(ny_ - 1, static_cast<int>((x(i, 1) - lo_(1)) / cell_));
    const int iz = std::min(nz_ - 1, static_cast<int>((x(i, 2) - lo_(2)) / cell_));
    cellOf_[i] = ix + nx_ * (iy + ny_ * iz);
    ++start_[cellOf_[i] + 1];
  }
  for (int c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) order_[fill[cellOf_[i]]++] = i;
}

void CellGrid::neighbourRuns(int i, std::vector<std::pair<int, int>>& runs) const {
  runs.clear();
  const int c = cellOf_[i];
  const int ix = c % nx_, iy = (c / nx_) % ny_, iz = c / (nx_ * ny_);
  const int x0 = std::max(0, ix - 1), x1 = std::min(nx_ - 1, ix + 1);
  for (int z = std::max(0, iz - 1); z <= std::min(nz_ - 1, iz + 1); ++z) {
    for (int y = std::max(0, iy - 1); y <= std::min(ny_ - 1, iy + 1); ++y) {
      const int row = nx_ * (y + ny_ * z);
      const int b = start_[row + x0], e = start_[row + x1 + 1];
      if (b < e) runs.emplace_back(b, e);
    }
  }
}

void SphereGrid::build(const Points& centre, const Eigen::VectorXd& radius, double reach) {
  count_ = static_cast<int>(centre.rows());
  start_.clear();
  entries_.clear();
  if (count_ == 0) return;
  const Eigen::VectorXd grown = radius.array() + reach;
  lo_ = (centre.colwise() - grown).colwise().minCoeff().transpose();
  const Eigen::Vector3d hi = (centre.colwise() + grown).colwise().maxCoeff().transpose();
  // Cells about the size of a typical grown sphere, and not more than a few million.
  std::vector<double> sizes(grown.data(), grown.data() + grown.size());
  std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
  cell_ = fitCell(lo_, hi, std::max(1e-9, sizes[sizes.size() / 2]), 2e6);
  nx_ = static_cast<int>((hi(0) - lo_(0)) / cell_) + 1;
  ny_ = static_cast<int>((hi(1) - lo_(1)) / cell_) + 1;
  nz_ = static_cast<int>((hi(2) - lo_(2)) / cell_) + 1;
  const int cells = nx_ * ny_ * nz_;
  auto range = [&](int k, int axis, int& a, int& b) {
    const int dims[3] = {nx_, ny_, nz_};
    a = std::max(0, static_cast<int>((centre(k, axis) - grown(k) - lo_(axis)) / cell_));
    b = std::min(dims[axis] - 1,
                 static_cast<int>((centre(k, axis) + grown(k) - lo_(axis)) / cell_));
  };
  // Two passes: count per cell, then fill in sphere order (so each cell's list ascends).
  std::vector<int> counts(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      start_.assign(cells + 1, 0);
      for (int c = 0; c < cells; ++c) start_[c + 1] = start_[c] + counts[c];
      entries_.resize(start_[cells]);
      fill.assign(start_.begin(), start_.end() - 1);
    }
    for (int k = 0; k < count_; ++k) {
      int x0, x1, y0, y1, z0, z1;
      range(k, 0, x0, x1), range(k, 1, y0, y1), range(k, 2, z0, z1);
      for (int z = z0; z <= z1; ++z) {
        for (int y = y0; y <= y1; ++y) {
          for (int x = x0; x <= x1; ++x) {
            const int c = x + nx_ * (y + ny_ * z);
            if (pass == 0) {
              ++counts[c];
            } else {
              entries_[fill[c]++] = k;
            }
          }
        }
      }
    }
  }
}

const int* SphereGrid::candidates(const Eigen::Vector3d& p, int& count) const {
  count = 0;
  if (count_ == 0) return nullptr;
  const Eigen::Vector3d q = (p - lo_) / cell_;
  if (!(q.minCoeff() >= 0.0) || q(0) >= nx_ || q(1) >= ny_ || q(2) >= nz_) return nullptr;
  const int c =
      static_cast<int>(q(0)) + nx_ * (static_cast<int>(q(1)) + ny_ * static_cast<int>(q(2)));
  count = start_[c + 1] - start_[c];
  return entries_.data() + start_[c];
}

}  // namespace findpath
