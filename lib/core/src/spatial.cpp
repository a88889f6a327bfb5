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
  cell_ = fitCell(lo_, hi, cell, 32.0 * n + 4096);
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

void CellGrid::neighbourRuns(int i, std::vector<std::pair<int, int>>& runs, int span) const {
  runs.clear();
  const int c = cellOf_[i];
  const int ix = c % nx_, iy = (c / nx_) % ny_, iz = c / (nx_ * ny_);
  const int x0 = std::max(0, ix - span), x1 = std::min(nx_ - 1, ix + span);
  for (int z = std::max(0, iz - span); z <= std::min(nz_ - 1, iz + span); ++z) {
    for (int y = std::max(0, iy - span); y <= std::min(ny_ - 1, iy + span); ++y) {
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

bool NeighbourLists::update(const Points& x, const Eigen::VectorXd& radius, ThreadPool* pool,
                            int parts, const Eigen::VectorXd* value) {
  const int n = static_cast<int>(x.rows());
  const bool threaded = parts > 1 && pool != nullptr;
  if (!threaded) parts = 1;  // the parts the lists and bounds_ are kept for
  // Two spheres close in by at most the sum of their moves: rebuilt once the two farthest moves
  // add up to 0.95 of the skin.
  bool rebuild = parts != parts_ || built_.rows() != n;
  if (!rebuild) {
    moved_ = (x - built_).rowwise().squaredNorm();
    double first = 0.0, second = 0.0;        // the two largest squared moves
    const bool finite = moved_.allFinite();  // else rebuilt, and the caller sees the state
    for (int i = 0; i < n; ++i) {
      const double d = moved_(i);
      if (d > second) {
        second = std::min(d, first);
        first = std::max(d, first);
      }
    }
    rebuild = !finite || !(std::sqrt(first) + std::sqrt(second) <= 0.95 * skin_);
  }
  ++updatesSinceBuild_;
  if (rebuild && built_.rows() == n) {
    // Fast spheres: a wider skin, so that a build serves several updates; slow ones: narrower.
    if (updatesSinceBuild_ < kUpdatesPerBuild) skin_ = std::min(1.5 * skin_, 4.0 * leastSkin_);
    if (updatesSinceBuild_ > 4 * kUpdatesPerBuild) skin_ = std::max(skin_ / 1.5, leastSkin_);
  }
  if (rebuild) {
    updatesSinceBuild_ = 0;
    // Cells of half the widest reach, looked at two each way: 125 half cells hold 0.58 of the
    // volume of 27 whole ones, so fewer candidates.
    grid_.build(x, 0.5 * (reach_ + skin_ + 2.0 * (n ? radius.maxCoeff() : 0.0)));
    records_.assign(n + 4, Record{kFar, kFar, kFar, 0.0});
    r_.assign(n + 4, 0.0);
    rank_.resize(n);
    for (int s = 0; s < n; ++s) rank_[grid_.order()[s]] = s;
  }
  // The sorted copies, each part of them by the thread whose rows read it most.
  auto refresh = [&](int begin, int end) {
    const std::vector<int>& order = grid_.order();
    for (int s = begin; s < end; ++s) {
      const int j = order[s];
      Record& o = records_[s];
      o.x = x(j, 0), o.y = x(j, 1), o.z = x(j, 2), r_[s] = radius(j);
      if (value) o.value = (*value)(j);
    }
  };
  if (threaded && !rebuild) {
    pool->run(parts, [&](int t) { refresh(bounds_[t], bounds_[t + 1]); });
  } else {
    refresh(0, n);
  }
  if (!rebuild) return false;
  built_ = x;
  parts_ = parts;
  ++builds_;
  partLists_.resize(std::max(1, parts));
  auto part = [&](int t) {
    Part& p = partLists_[t];
    build(n * t / parts, n * (t + 1) / parts, p.entries, p.counts, p.runs);
  };
  if (!threaded) {
    partLists_.resize(1);
    part(0);
  } else {
    pool->run(parts, part);
  }
  start_.assign(1, 0);
  entries_.clear();
  for (int t = 0; t < parts; ++t) {
    const Part& p = partLists_[t];
    for (int c : p.counts) start_.push_back(start_.back() + c);
    entries_.insert(entries_.end(), p.entries.begin(), p.entries.end());
  }
  bounds_.resize(parts + 1);
  for (int t = 0; t <= parts; ++t) bounds_[t] = balancedBound(t, parts);
  return true;
}

int NeighbourLists::balancedBound(int t, int parts) const {
  constexpr long long rowCost = kRowCost;
  const int n = static_cast<int>(rank_.size());
  if (t <= 0) return 0;
  if (t >= parts) return n;
  // The first row s whose entries before it, plus rowCost for each row, reach t / parts of all.
  const double goal = static_cast<double>(start_[n] + rowCost * n) * t / parts;
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (static_cast<double>(start_[mid] + rowCost * mid) < goal) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

void NeighbourLists::build(int begin, int end, std::vector<int>& out, std::vector<int>& counts,
                           std::vector<std::pair<int, int>>& runs) const {
  const std::vector<int>& order = grid_.order();
  const double reach = reach_ + skin_;
  out.clear();
  counts.clear();
  int cell = -1, total = 0;
  for (int si = begin; si < end; ++si) {
    // Rows come cell by cell: the runs around a cell serve all of its rows.
    if (grid_.cellOf(order[si]) != cell) {
      cell = grid_.cellOf(order[si]);
      grid_.neighbourRuns(order[si], runs, 2);
      total = 0;
      for (const auto& [b, e] : runs) total += e - b;
    }
    const size_t at = out.size();
    out.resize(at + total);
    int* o = out.data() + at;
    int kept = 0;
    const Record& own = records_[si];
    const double xi = own.x, yi = own.y, zi = own.z, reachI = reach + r_[si];
    // Without a branch per candidate: each is written, and kept if within reach + skin.
    for (const auto& [b, e] : runs) {
      for (int s = b; s < e; ++s) {
        const Record& c = records_[s];
        const double dx = xi - c.x, dy = yi - c.y, dz = zi - c.z;
        const double limit = reachI + r_[s];
        o[kept] = s;
        kept += (dx * dx + dy * dy + dz * dz < limit * limit) & (s != si);
      }
    }
    out.resize(at + kept);
    counts.push_back(kept);
  }
}

}  // namespace findpath
