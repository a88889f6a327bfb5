// Uniform grids of cubic cells, for the neighbours a local L or a clearance needs: never a scan
// of all pairs. Both are deterministic: candidates come in a fixed order for given positions.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "findpath/core/points.hpp"
#include "findpath/core/thread_pool.hpp"

namespace findpath {

// Points binned into cells, rebuilt from their positions (a counting sort, O(n)). Everything
// within `span` cell sizes of a point lies in the (2 span + 1)^3 cells around its own.
class CellGrid {
 public:
  // cell: the cell size; it is enlarged where the points' box would need more than about
  // 32 n + 4096 cells (a grid that large would cost more than it saves).
  void build(const Points& x, double cell);
  // Sorted position s -> index of the point; points of one cell are contiguous, in index order.
  const std::vector<int>& order() const { return order_; }
  // Ranges [begin, end) of sorted positions of the cells around point i, `span` cells each way
  // (span 1: up to 9 runs of 3 cells, one per neighbouring row of cells; span 2: up to 25 runs of
  // 5, for a grid built with half the cell size).
  void neighbourRuns(int i, std::vector<std::pair<int, int>>& runs, int span = 1) const;
  double cell() const { return cell_; }
  int cellOf(int i) const { return cellOf_[i]; }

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
  // The spheres `subset` names (indices into centre and radius, ascending), or all of them.
  void build(const Points& centre, const Eigen::VectorXd& radius, double reach,
             const std::vector<int>& subset);
  void build(const Points& centre, const Eigen::VectorXd& radius, double reach);
  // The spheres (indices into centre, ascending) entered in the cell of p; empty outside the grid.
  const int* candidates(const Eigen::Vector3d& p, int& count) const;
  bool empty() const { return count_ == 0; }

 private:
  double cell_ = 1.0;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> start_, entries_;
  int count_ = 0;
};

// For each of n spheres, the others whose surfaces are within `reach` + `skin` of its own (a
// Verlet list): every pair within `reach` stays listed until the two farthest moves since the
// build add up to the skin, and update() rebuilds them before that. The spheres are kept in the
// order of the grid the lists came from, with their positions refreshed at every update, so that a
// row reads its neighbours from nearby memory. Deterministic: the lists depend on the positions of
// the builds alone, not on the threads that built them.
class NeighbourLists {
 public:
  // skin: the least skin; it grows (up to 4 times) where the spheres move so fast that the
  // lists would be rebuilt more often than every kUpdatesPerBuild updates, and shrinks back.
  NeighbourLists(double reach, double skin) : reach_(reach), skin_(skin), leastSkin_(skin) {}

  // The positions now (radius and value: per sphere, value carried along in sorted order for the
  // caller, in Record::value; without it the records keep what they held, zeros after a
  // rebuild; the radii are read at a rebuild, and must be the same at every update). Rebuilds
  // the lists when needed and returns whether it did; the work is split among the pool's threads
  // in `parts` parts (1 without a pool).
  // before(begin, end), where given, is called first for ranges of the spheres that cover them
  // all, each on one of the pool's threads (the caller computes value there).
  bool update(const Points& x, const Eigen::VectorXd& radius, ThreadPool* pool, int parts,
              const Eigen::VectorXd* value = nullptr,
              const std::function<void(int, int)>& before = {});

  const std::vector<int>& order() const { return grid_.order(); }  // position -> sphere
  const std::vector<int>& rank() const { return rank_; }           // sphere -> position
  // A sphere's centre and value, together: a row reads four neighbours' records as four loads.
  struct alignas(32) Record {
    double x, y, z, value;
  };
  // The spheres in that order, padded with 4 far records (value 0) and radii 0: position n is
  // one of them.
  const std::vector<Record>& records() const { return records_; }
  const std::vector<double>& r() const { return r_; }
  // The update's parts of the sorted positions, each of about the same work, counted as list
  // entries plus kRowCost for each row (one part before the first update). Between rebuilds,
  // part t of the sorted copies is refreshed by thread t of the pool, whose cache it is then in:
  // its rows are best read there (a row's result does not depend on the part it is in).
  const Partition& work() const { return work_; }
  // The sorted positions in `parts` parts of about the same work, counted as work() counts it
  // (for a job whose grain differs from the update's).
  Partition balanced(int parts) const;
  static constexpr int kRowCost = 8;
  // The neighbours of the sphere at sorted position s: sorted positions, ascending.
  const int* row(int s, int& count) const {
    count = static_cast<int>(start_[s + 1] - start_[s]);
    return entries_.data() + start_[s];
  }
  // Where the row of sorted position s starts among all the rows' entries (row(s)'s first).
  long long rowStart(int s) const { return start_[s]; }
  long long builds() const { return builds_; }
  long long entries() const { return static_cast<long long>(entries_.size()); }
  // Where a padding entry sits: far enough that nothing is near it, near enough that its squares
  // stay finite.
  static constexpr double kFar = 1e100;

 private:
  struct Part;
  void build(int begin, int end, Part& part) const;
  int balancedBound(int t, int parts) const;
  int within(const int* cand, int len, int self, double xi, double yi, double zi, double reachI,
             int* o) const;

  static constexpr int kUpdatesPerBuild = 12;
  static constexpr int kAhead = 48;  // how many spheres ahead the refresh asks for their lines
  double reach_, skin_, leastSkin_;
  long long updatesSinceBuild_ = 0;
  CellGrid grid_;
  Points built_;
  Eigen::VectorXd moved_;         // squared moves since the build
  struct alignas(128) Farthest {  // a part's two largest squared moves, and whether all finite
    double first = 0.0, second = 0.0;
    bool finite = true;
  };
  std::vector<Farthest> farthest_;
  int parts_ = 0;
  long long builds_ = 0;
  std::vector<Record> records_;
  std::vector<double> r_;
  std::vector<int> rank_;
  Partition work_;
  std::vector<long long> start_;
  std::vector<int> entries_;
  struct alignas(128) Part {  // one per thread, on cache lines of its own
    std::vector<int> entries, counts, candidates;
    std::vector<std::pair<int, int>> runs;
  };
  std::vector<Part> partLists_;
};

}  // namespace findpath
