#include "findpath/core/spatial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "records_simd.hpp"

namespace findpath {

namespace {

// The extent of [lo, hi] along each axis, where it is a finite number >= 0 (else 0: the box of
// points that are not all finite, on which the run stops, still gets a grid).
Eigen::Vector3d extentOf(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Eigen::Vector3d e = hi - lo;
  for (int a = 0; a < 3; ++a) {
    if (!(e(a) >= 0.0 && e(a) <= std::numeric_limits<double>::max())) e(a) = 0.0;
  }
  return e;
}

// The box [lo, hi] made finite: an axis whose bounds are not both finite numbers (points that are
// not all finite: the run stops on them) shrinks to a point.
void finiteBox(Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(lo(a))) lo(a) = std::isfinite(hi(a)) ? hi(a) : 0.0;
  }
  hi = lo + extentOf(lo, hi);
}

// The cells along an axis of this extent, as the grids make them.
int cellsAlong(double extent, double cell) {
  return static_cast<int>(std::floor(extent / cell)) + 1;
}

// A cell size no smaller than `cell` for which the box [lo, hi] has at most `most` cells, counted
// as the grids make them; a cell that is not a positive finite number becomes the widest extent.
double fitCell(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell, double most) {
  const Eigen::Vector3d extent = extentOf(lo, hi);
  const double widest = extent.maxCoeff();
  if (!(cell > 0.0 && cell <= std::numeric_limits<double>::max()))
    cell = widest > 0.0 ? widest : 1.0;
  // Never more than `most` cells along the widest axis, so that their product stays finite.
  cell = std::max(cell, widest / most);
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) cells *= std::floor(extent(a) / cell) + 1.0;
    if (cells <= most) return cell;
    cell *= std::max(1.01, std::cbrt(cells / most));
  }
}

// The cell of coordinate v along an axis of `count` cells from lo; a value outside the grid (or
// not a number) goes to the nearest end.
int cellIndex(double v, double lo, double cell, int count) {
  const double q = (v - lo) / cell;
  return q >= 0.0 ? static_cast<int>(std::min(q, count - 1.0)) : 0;
}

}  // namespace

void CellGrid::build(const Points& x, double cell) {
  const int n = static_cast<int>(x.rows());
  lo_.setZero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  if (n > 0) {
    lo_ = x.colwise().minCoeff().transpose();
    hi = x.colwise().maxCoeff().transpose();
  }
  finiteBox(lo_, hi);
  cell_ = fitCell(lo_, hi, cell, 32.0 * n + 4096);
  nx_ = cellsAlong(hi(0) - lo_(0), cell_);
  ny_ = cellsAlong(hi(1) - lo_(1), cell_);
  nz_ = cellsAlong(hi(2) - lo_(2), cell_);
  const int cells = nx_ * ny_ * nz_;
  cellOf_.resize(n);
  start_.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int ix = cellIndex(x(i, 0), lo_(0), cell_, nx_);
    const int iy = cellIndex(x(i, 1), lo_(1), cell_, ny_);
    const int iz = cellIndex(x(i, 2), lo_(2), cell_, nz_);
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
  std::vector<int> all(centre.rows());
  for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  build(centre, radius, reach, all);
}

void SphereGrid::build(const Points& centre, const Eigen::VectorXd& radius, double reach,
                       const std::vector<int>& subset) {
  count_ = static_cast<int>(subset.size());
  start_.clear();
  entries_.clear();
  if (count_ == 0) return;
  Points c(count_, 3);
  Eigen::VectorXd grown(count_);
  for (int q = 0; q < count_; ++q) {
    c.row(q) = centre.row(subset[q]);
    grown(q) = radius(subset[q]) + reach;
  }
  lo_ = (c.colwise() - grown).colwise().minCoeff().transpose();
  Eigen::Vector3d hi = (c.colwise() + grown).colwise().maxCoeff().transpose();
  finiteBox(lo_, hi);
  // Cells about the size of a typical grown sphere, and not more than a few million.
  std::vector<double> sizes(grown.data(), grown.data() + grown.size());
  std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
  cell_ = fitCell(lo_, hi, sizes[sizes.size() / 2], 2e6);
  nx_ = cellsAlong(hi(0) - lo_(0), cell_);
  ny_ = cellsAlong(hi(1) - lo_(1), cell_);
  nz_ = cellsAlong(hi(2) - lo_(2), cell_);
  const int cells = nx_ * ny_ * nz_;
  auto range = [&](int q, int axis, int& a, int& b) {
    const int dims[3] = {nx_, ny_, nz_};
    a = cellIndex(c(q, axis) - grown(q), lo_(axis), cell_, dims[axis]);
    b = cellIndex(c(q, axis) + grown(q), lo_(axis), cell_, dims[axis]);
  };
  // Two passes: count per cell, then fill in sphere order (so each cell's list ascends).
  std::vector<int> counts(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      start_.assign(cells + 1, 0);
      for (int cl = 0; cl < cells; ++cl) start_[cl + 1] = start_[cl] + counts[cl];
      entries_.resize(start_[cells]);
      fill.assign(start_.begin(), start_.end() - 1);
    }
    for (int q = 0; q < count_; ++q) {
      int x0, x1, y0, y1, z0, z1;
      range(q, 0, x0, x1), range(q, 1, y0, y1), range(q, 2, z0, z1);
      for (int z = z0; z <= z1; ++z) {
        for (int y = y0; y <= y1; ++y) {
          for (int x = x0; x <= x1; ++x) {
            const int cl = x + nx_ * (y + ny_ * z);
            if (pass == 0) {
              ++counts[cl];
            } else {
              entries_[fill[cl]++] = subset[q];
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
  const int dims[3] = {nx_, ny_, nz_};
  for (int a = 0; a < 3; ++a) {
    if (!(q(a) >= 0.0 && q(a) < dims[a])) return nullptr;  // outside, or not a number
  }
  const int c =
      static_cast<int>(q(0)) + nx_ * (static_cast<int>(q(1)) + ny_ * static_cast<int>(q(2)));
  count = start_[c + 1] - start_[c];
  return entries_.data() + start_[c];
}

bool NeighbourLists::update(const Points& x, const Eigen::VectorXd& radius, ThreadPool* pool,
                            int parts, const Eigen::VectorXd* value,
                            const std::function<void(int, int)>& before) {
  const int n = static_cast<int>(x.rows());
  const bool threaded = parts > 1 && pool != nullptr;
  if (!threaded) parts = 1;  // the parts the lists and work_ are kept for
  ThreadPool* const threads = threaded ? pool : nullptr;
  const Partition uniform = Partition::uniform(n, parts);
  // Two spheres close in by at most the sum of their moves: rebuilt once the two farthest moves
  // add up to 0.95 of the skin. The moves (and the caller's `before`) in parts of the spheres.
  bool rebuild = parts != parts_ || built_.rows() != n;
  if (!rebuild) moved_.resize(n);
  farthest_.assign(parts, Farthest{});
  parallelFor(threads, uniform, [&](int begin, int end, int t) {
    if (before) before(begin, end);
    if (rebuild) return;
    Farthest& f = farthest_[t];
    moved_.segment(begin, end - begin) =
        (x.middleRows(begin, end - begin) - built_.middleRows(begin, end - begin))
            .rowwise()
            .squaredNorm();
    f.finite = moved_.segment(begin, end - begin).allFinite();  // else rebuilt; the caller sees
    for (int i = begin; i < end; ++i) {
      const double d = moved_(i);
      if (d > f.second) {
        f.second = std::min(d, f.first);
        f.first = std::max(d, f.first);
      }
    }
  });
  if (!rebuild) {
    double first = 0.0, second = 0.0;  // the two largest of all: among the parts' two largest
    bool finite = true;
    for (const Farthest& f : farthest_) {
      finite = finite && f.finite;
      for (double d : {f.first, f.second}) {
        if (d > second) {
          second = std::min(d, first);
          first = std::max(d, first);
        }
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
    // Cells of the widest reach, the 27 around a sphere's own looked at (in 9 runs of 3). Half
    // cells, 125 of them, would hold 0.58 of the candidates, but each has under one sphere in a
    // swarm spaced 8 radii apart: their runs cost more than the candidates they save (a build of
    // 10,000: 1.1 against 3.3 ms on one thread).
    grid_.build(x, reach_ + skin_ + 2.0 * (n ? radius.maxCoeff() : 0.0));
    records_.assign(n + 4, Record{kFar, kFar, kFar, 0.0});
    r_.assign(n + 4, 0.0);
    rank_.resize(n);
    for (int s = 0; s < n; ++s) {
      rank_[grid_.order()[s]] = s;
      r_[s] = radius(grid_.order()[s]);  // the radii do not change between builds
    }
  }
  // The sorted copies, each part of them by the thread whose rows read it most.
  auto refresh = [&](int begin, int end, int) {
    const std::vector<int>& order = grid_.order();
    for (int s = begin; s < end; ++s) {
      // Random spheres' numbers: their lines asked for some spheres ahead, so that they come
      // from memory (at 100,000 spheres) while the ones before them are copied.
      if (s + kAhead < end) {
        const int ahead = order[s + kAhead];
        for (int a = 0; a < 3; ++a) __builtin_prefetch(&x(ahead, a));
        if (value) __builtin_prefetch(&(*value)(ahead));
      }
      const int j = order[s];
      Record& o = records_[s];
      o.x = x(j, 0), o.y = x(j, 1), o.z = x(j, 2);
      if (value) o.value = (*value)(j);
    }
  };
  if (threaded && !rebuild) {
    parallelFor(pool, work_, refresh);
  } else {
    refresh(0, n, 0);
  }
  if (!rebuild) return false;
  built_ = x;
  parts_ = parts;
  ++builds_;
  partLists_.resize(parts);
  parallelFor(threads, uniform,
              [&](int begin, int end, int t) { build(begin, end, partLists_[t]); });
  start_.assign(1, 0);
  entries_.clear();
  for (int t = 0; t < parts; ++t) {
    const Part& p = partLists_[t];
    for (int c : p.counts) start_.push_back(start_.back() + c);
    entries_.insert(entries_.end(), p.entries.begin(), p.entries.end());
  }
  work_ = balanced(parts);
  return true;
}

Partition NeighbourLists::balanced(int parts) const {
  Partition p;
  p.bounds.resize(parts + 1);
  for (int t = 0; t <= parts; ++t) p.bounds[t] = balancedBound(t, parts);
  return p;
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

namespace {

#if defined(__AVX__)
// For each 4-bit mask, the lanes whose bits are set, in ascending order (then zeros).
struct KeptLanes {
  alignas(16) int lanes[16][4] = {};
  constexpr KeptLanes() {
    for (int m = 0; m < 16; ++m) {
      int k = 0;
      for (int b = 0; b < 4; ++b) {
        if (m & (1 << b)) lanes[m][k++] = b;
      }
      while (k < 4) lanes[m][k++] = 0;
    }
  }
};
constexpr KeptLanes kKept;  // built by the compiler: ready before any static initialiser
#endif

}  // namespace

// Writes at o the candidates (sorted positions, len of them, a multiple of 4 filled up with
// padding positions) whose spheres are within reachI + r_s of (xi, yi, zi), but `self`, in the
// candidates' order; returns how many.
int NeighbourLists::within(const int* cand, int len, int self, double xi, double yi, double zi,
                           double reachI, int* o) const {
  int kept = 0;
#if defined(__AVX__)
  // Four candidates at a time, their records loaded and transposed in registers; the
  // comparisons are those of the scalar loop below (the same lists), and the kept positions are
  // packed by a table.
  const __m256d px = _mm256_set1_pd(xi), py = _mm256_set1_pd(yi), pz = _mm256_set1_pd(zi);
  const __m256d reach = _mm256_set1_pd(reachI);
  const __m128i own = _mm_set1_epi32(self);
  for (int k = 0; k < len; k += 4) {
    const int* c = cand + k;
    __m256d x, y, z, value;
    simd::loadRecords(records_.data(), c, x, y, z, value);
    const __m256d dx = _mm256_sub_pd(px, x), dy = _mm256_sub_pd(py, y), dz = _mm256_sub_pd(pz, z);
    const __m256d q = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                    _mm256_mul_pd(dz, dz));
    const __m256d limit =
        _mm256_add_pd(reach, _mm256_set_pd(r_[c[3]], r_[c[2]], r_[c[1]], r_[c[0]]));
    const __m128i index = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c));
    const int near = _mm256_movemask_pd(_mm256_cmp_pd(q, _mm256_mul_pd(limit, limit), _CMP_LT_OQ));
    const int mine = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(index, own)));
    const int mask = near & ~mine;
    const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kKept.lanes[mask]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(o + kept),
                     _mm_castps_si128(_mm_permutevar_ps(_mm_castsi128_ps(index), lanes)));
    kept += __builtin_popcount(static_cast<unsigned>(mask));
  }
#else
  // Without a branch per candidate: each is written, and kept if within reach.
  for (int k = 0; k < len; ++k) {
    const int s = cand[k];
    const Record& c = records_[s];
    const double dx = xi - c.x, dy = yi - c.y, dz = zi - c.z;
    const double limit = reachI + r_[s];
    o[kept] = s;
    kept += (dx * dx + dy * dy + dz * dz < limit * limit) & (s != self);
  }
#endif
  return kept;
}

void NeighbourLists::build(int begin, int end, Part& part) const {
  const std::vector<int>& order = grid_.order();
  const int n = static_cast<int>(order.size());
  const double reach = reach_ + skin_;
  std::vector<int>& out = part.entries;
  std::vector<int>& cand = part.candidates;
  part.counts.clear();
  size_t used = 0;
  int cell = -1;
  for (int si = begin; si < end; ++si) {
    // Rows come cell by cell: the candidates around a cell serve all of its rows. They are
    // gathered into one list (filled up to whole groups of 4 with position n, a far padding
    // record), so that short runs of cells do not leave lanes empty.
    if (grid_.cellOf(order[si]) != cell) {
      cell = grid_.cellOf(order[si]);
      grid_.neighbourRuns(order[si], part.runs, 1);
      size_t total = 0;
      for (const auto& [b, e] : part.runs) total += e - b;
      cand.resize(total + 3);
      int* c = cand.data();
      for (const auto& [b, e] : part.runs) {
        for (int s = b; s < e; ++s) *c++ = s;
      }
      while ((c - cand.data()) % 4 != 0) *c++ = n;
      cand.resize(c - cand.data());
    }
    // Room for every candidate, grown (rarely) by doubling.
    if (out.size() < used + cand.size()) out.resize(2 * (used + cand.size()));
    const Record& own = records_[si];
    const int kept = within(cand.data(), static_cast<int>(cand.size()), si, own.x, own.y, own.z,
                            reach + r_[si], out.data() + used);
    used += kept;
    part.counts.push_back(kept);
  }
  out.resize(used);
}

}  // namespace findpath
