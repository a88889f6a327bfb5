#include "findpath/core/metrics.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "findpath/core/controller.hpp"
#include "findpath/core/liapunov.hpp"
#include "findpath/core/spatial.hpp"
#include "findpath/core/thread_pool.hpp"
#include "records_simd.hpp"

namespace findpath {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// L is a sum of terms of either sign's rounding; rises below this fraction of L(0) are rounding.
constexpr double kRoundingRise = 1e-12;
// Objects of the clearances' pass worth a thread of their own.
constexpr long long kClearanceGrain = 1000;
// Buckets of a plotted series: finer than a figure's pixels.
constexpr int kBuckets = 2000;
// Pairs whose clearance is followed one by one (few objects and obstacles only).
constexpr int kMostPairObstacles = 64;

void consider(Clearance& best, double value, const std::string& a, const std::string& b, double t) {
  if (value < best.value || !best.known()) best = {value, a, b, t};
}

}  // namespace

Series::Series(std::string name, long long steps, int buckets)
    : name_(std::move(name)),
      steps_(std::max(1LL, steps)),
      buckets_(static_cast<size_t>(std::max(1LL, std::min<long long>(buckets, steps_)))),
      filled_(buckets_.size(), false) {}

void Series::add(long long step, double t, double value) {
  if (buckets_.empty() || !std::isfinite(value)) return;
  const size_t k =
      std::min(buckets_.size() - 1,
               static_cast<size_t>(step * static_cast<long long>(buckets_.size()) / steps_));
  Bucket& b = buckets_[k];
  if (!filled_[k]) {
    b = {t, value, t, value};
    filled_[k] = true;
    ++used_;
    return;
  }
  if (value < b.vMin) b.tMin = t, b.vMin = value;
  if (value > b.vMax) b.tMax = t, b.vMax = value;
}

std::vector<std::pair<double, double>> Series::points() const {
  std::vector<std::pair<double, double>> out;
  for (size_t k = 0; k < buckets_.size(); ++k) {
    if (!filled_[k]) continue;
    const Bucket& b = buckets_[k];
    if (b.tMin == b.tMax) {
      out.emplace_back(b.tMin, b.vMin);
    } else if (b.tMin < b.tMax) {
      out.emplace_back(b.tMin, b.vMin);
      out.emplace_back(b.tMax, b.vMax);
    } else {
      out.emplace_back(b.tMax, b.vMax);
      out.emplace_back(b.tMin, b.vMin);
    }
  }
  return out;
}

double Series::minimumUntil(double t) const {
  double best = kInf;
  for (size_t k = 0; k < buckets_.size(); ++k) {
    if (!filled_[k]) continue;
    if (buckets_[k].tMin <= t) best = std::min(best, buckets_[k].vMin);
    if (buckets_[k].tMax > t && buckets_[k].tMin > t) break;
  }
  return best;
}

struct RunMonitor::Impl {
  // What one part of the rows found: this step's smallest clearances, and the closest pair of
  // each sense (b: an object, or a fixed antitarget when fixed).
  struct Closest {
    double value = kInf;
    int a = -1, b = -1;
    bool fixed = false;
    // Where the pair stands in the order the rows meet it from its first object (that row's
    // position, and the entry's there): of equal values, the first in that order is kept.
    int row = 0, entry = 0;
  };
  struct alignas(128) Part {  // one per thread, on cache lines of its own
    double stepPoint = kInf, stepSolid = kInf;
    Closest point, solid;
  };
  const Model& m;
  int n;
  long long steps;
  Report rep;
  // Per object, while the run goes.
  std::vector<double> restSince;    // NaN: moving (or inside its target)
  std::vector<bool> seenSaturated;  // objects named in the limits' saturation so far
  bool lastSaturated = false;       // the last step observed was saturated
  std::vector<Eigen::Vector3d> restAt;
  Points lastX;
  long long step = 0;
  double lastT = 0.0;
  // L at the last two steps, for central differences and rises.
  double l1 = 0.0, l2 = 0.0, t1 = 0.0, t2 = 0.0, d1 = 0.0, d2 = 0.0;
  double worst = 0.0, scale = 0.0;
  double riseDissipation = 0.0, riseStep = 0.0;
  // Pairs followed one by one: object pairs, then per object its targets and obstacles.
  bool byPair = false;
  std::vector<int> pairOf;                   // object pair (i, j > i) -> index, row-major over i
  std::vector<double> pairPoint, pairSolid;  // this step's values
  std::vector<double> distances, controls;   // this step's, per object (many objects)
  double lastSolid = kInf;
  // Many objects: the pairs within reach, from the run's neighbour lists and the model's grid of
  // fixed antitargets, in parts among the run's threads.
  ThreadPool* pool = nullptr;
  std::vector<Part> partsOf;
  // Each object pair is met once, from the row earlier in the lists' order, which lowers the
  // other object's least clearance in its part's `lowered` (object order); merged after the
  // pass with each row's own (`own`). `least`: every object's least clearance before the pass,
  // in the lists' order, bounding what an entry could lower.
  std::vector<std::vector<double>> lowered;
  std::vector<double> own, least;
  std::vector<double> leastOf;  // each object's least clearance so far, in object order

  Impl(const Model& model, long long expectedSteps, ThreadPool* threads)
      : m(model), n(model.objectCount()), steps(expectedSteps + 1), pool(threads) {
    rep.objects.resize(n);
    restSince.assign(n, std::nan(""));
    seenSaturated.assign(n, false);
    restAt.assign(n, Eigen::Vector3d::Zero());
    const double r = m.objectRadius().minCoeff();
    rep.stallTolerance = {1e-3 * r, 1e-3 * r, std::min(1.0, 0.1 * m.duration())};
    for (int i = 0; i < n; ++i) {
      rep.objects[i].name = m.objectName(i);
      rep.objects[i].minClearance = kInf;
    }
    rep.pointClearance.value = rep.solidClearance.value = kInf;
    // Every pair where they are few; beyond, the pairs within a reach (the model's), found
    // through the run's neighbour lists and the model's grid.
    rep.clearanceReach = m.clearanceReach();
    RunSeries& s = rep.series;
    s.liapunov = Series("L", steps, kBuckets);
    s.dLdt = Series("dL/dt", steps, kBuckets);
    s.dissipation = Series("-sum r^T K r", steps, kBuckets);
    s.clearancePoint = Series("point", steps, kBuckets);
    s.clearanceSolid = Series("solid", steps, kBuckets);
    if (n <= kObjectsShownOneByOne) {
      for (int i = 0; i < n; ++i) {
        s.distance.emplace_back(m.objectName(i), steps, kBuckets);
        s.controlX.emplace_back(m.objectName(i), steps, kBuckets);
        s.controlY.emplace_back(m.objectName(i), steps, kBuckets);
        s.controlZ.emplace_back(m.objectName(i), steps, kBuckets);
      }
      byPair = m.obstacleCount() <= kMostPairObstacles;
    } else {
      for (const char* p : {"min", "median", "90th percentile", "max"}) {
        s.distancePercentiles.emplace_back(p, steps, kBuckets);
        s.controlPercentiles.emplace_back(p, steps, kBuckets);
      }
    }
    if (byPair) {
      pairOf.assign(static_cast<size_t>(n) * n, -1);
      auto add = [&](const std::string& name) {
        s.pairs.push_back(
            {name, Series("point", steps, kBuckets), Series("solid", steps, kBuckets), kInf});
        return static_cast<int>(s.pairs.size()) - 1;
      };
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j)
          pairOf[i * n + j] = add(m.objectName(i) + "-" + m.objectName(j));
      }
      // Then object i against each other target and each obstacle: index base + i * (n + q) ...
      for (int i = 0; i < n; ++i) {
        for (int k = 0; k < n; ++k) {
          if (k != i) add(m.objectName(i) + "-" + m.fixedName(k));
        }
        for (int q = 0; q < m.obstacleCount(); ++q)
          add(m.objectName(i) + "-" + m.obstacles()[q].name);
      }
      pairPoint.assign(s.pairs.size(), kInf);
      pairSolid.assign(s.pairs.size(), kInf);
    }
  }

  // Index of the pair (object i, fixed antitarget k) among the followed pairs.
  int fixedPairIndex(int i, int k) const {
    const int objectPairs = n * (n - 1) / 2;
    const int perObject = n - 1 + m.obstacleCount();
    const int q = k < n ? (k < i ? k : k - 1) : n - 1 + m.fixedOwner(k);
    return objectPairs + i * perObject + q;
  }

  // One object pair's clearances this step.
  void objectPair(int i, int j, double t, const Points& x, double& stepPoint, double& stepSolid) {
    const Eigen::VectorXd& r = m.objectRadius();
    const double d = (x.row(i) - x.row(j)).norm();
    const double ri = r(i), rj = r(j);
    const double solid = d - ri - rj;
    // The point sense is asymmetric: the larger sphere's surface is nearer the other centre.
    const bool jLarger = rj >= ri;
    const double point = d - (jLarger ? rj : ri);
    if (point < rep.pointClearance.value || !rep.pointClearance.known()) {
      consider(rep.pointClearance, point, jLarger ? m.objectName(i) : m.objectName(j),
               jLarger ? m.objectName(j) : m.objectName(i), t);
    }
    if (solid < rep.solidClearance.value || !rep.solidClearance.known()) {
      consider(rep.solidClearance, solid, m.objectName(i), m.objectName(j), t);
    }
    stepPoint = std::min(stepPoint, point);
    stepSolid = std::min(stepSolid, solid);
    rep.objects[i].minClearance = std::min(rep.objects[i].minClearance, solid);
    rep.objects[j].minClearance = std::min(rep.objects[j].minClearance, solid);
    if (byPair) {
      pairPoint[pairOf[i * n + j]] = point;
      pairSolid[pairOf[i * n + j]] = solid;
    }
  }

  // Object i against fixed antitarget k this step.
  void fixedPair(int i, int k, double t, const Points& x, double& stepPoint, double& stepSolid) {
    const double point = (x.row(i) - m.fixedCenter().row(k)).norm() - m.fixedRadius()(k);
    const double solid = point - m.objectRadius()(i);
    if (point < rep.pointClearance.value || !rep.pointClearance.known()) {
      consider(rep.pointClearance, point, m.objectName(i), m.fixedName(k), t);
    }
    if (solid < rep.solidClearance.value || !rep.solidClearance.known()) {
      consider(rep.solidClearance, solid, m.objectName(i), m.fixedName(k), t);
    }
    stepPoint = std::min(stepPoint, point);
    stepSolid = std::min(stepSolid, solid);
    rep.objects[i].minClearance = std::min(rep.objects[i].minClearance, solid);
    if (byPair) {
      const int p = fixedPairIndex(i, k);
      pairPoint[p] = std::min(pairPoint[p], point);
      pairSolid[p] = std::min(pairSolid[p], solid);
    }
  }

  // The clearances of the pairs that matter (object pairs; objects and the obstacles and avoided
  // targets), every pair where they are few, else the pairs within reach found through grids.
  void clearances(double t, const Points& x, const NeighbourLists* lists) {
    double stepPoint = kInf, stepSolid = kInf;
    if (byPair) {
      std::fill(pairPoint.begin(), pairPoint.end(), kInf);
      std::fill(pairSolid.begin(), pairSolid.end(), kInf);
    }
    if (rep.clearanceReach == 0.0) {
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) objectPair(i, j, t, x, stepPoint, stepSolid);
        for (int k = 0; k < m.fixedCount(); ++k) {
          if (m.fixedOfInterest(i, k)) fixedPair(i, k, t, x, stepPoint, stepSolid);
        }
      }
    } else {
      nearPairs(t, x, *lists, stepPoint, stepSolid);
    }
    rep.series.clearancePoint.add(step, t, stepPoint);
    rep.series.clearanceSolid.add(step, t, stepSolid);
    lastSolid = stepSolid;
    if (byPair) {
      for (size_t p = 0; p < pairPoint.size(); ++p) {
        RunSeries::Pair& pair = rep.series.pairs[p];
        pair.point.add(step, t, pairPoint[p]);
        pair.solid.add(step, t, pairSolid[p]);
        pair.closest = std::min(pair.closest, pairSolid[p]);
      }
    }
  }

  // c takes the pair (value, a, b) where its value is smaller, or equal and the pair comes
  // first in the rows' order (at: its row and entry, asked for only then); never a NaN, as the
  // plain "smaller" test it replaced never took one.
  template <class At>
  static void keep(Closest& c, double value, int a, int b, bool fixed, At at) {
    if (!(value <= c.value)) return;
    const auto [row, entry] = at();
    if (value < c.value || row < c.row || (row == c.row && entry < c.entry))
      c = {value, a, b, fixed, row, entry};
  }
  static bool before(const Closest& x, const Closest& y) {
    return x.a >= 0 &&
           (y.a < 0 || x.value < y.value ||
            (x.value == y.value && (x.row < y.row || (x.row == y.row && x.entry < y.entry))));
  }

  // The pairs within reach, through the lists (rows in their order, split among the pool's
  // threads) and the fixed grid. Each object pair is met once, from the row earlier in the
  // lists' order, and gives both objects' least clearances with the operations the other row
  // would have used ((reach + ri) + rj, (d - ri) - rj from i's side), so the result is the same
  // as meeting it from both; of equal clearances, the first in the order of the rows of the
  // pairs' first objects is kept. The same result for any number of threads.
  void nearPairs(double t, const Points& x, const NeighbourLists& a, double& stepPoint,
                 double& stepSolid) {
    const double reach = rep.clearanceReach;
    const std::vector<int>& order = a.order();
    // In the lists' parts, of about equal work (and each in the cache of the thread that
    // refreshed its records), whatever the number of parts: the result is the same.
    const Partition parts = a.work();
    partsOf.resize(std::max<size_t>(partsOf.size(), parts.parts()));
    if (lowered.size() < static_cast<size_t>(parts.parts())) lowered.resize(parts.parts());
    for (int part = 0; part < parts.parts(); ++part) lowered[part].resize(n, kInf);
    own.resize(n);
    least.resize(n);
    if (leastOf.empty()) {
      leastOf.resize(n);
      for (int i = 0; i < n; ++i) leastOf[i] = rep.objects[i].minClearance;
    }
    parallelFor(pool, Partition::uniform(n, parts.parts()), [&](int begin, int end, int) {
      for (int s = begin; s < end; ++s) least[s] = leastOf[order[s]];
    });
    const double* rr = a.r().data();
    auto rows = [&](int begin, int end, int part) {
      Part& p = partsOf[part];
      std::vector<double>& low = lowered[part];
      p.stepPoint = p.stepSolid = kInf;
      p.point = p.solid = Closest{};
      for (int si = begin; si < end; ++si) {
        const int i = order[si];
        const double ri = rr[si];
        double mine = least[si];
        int count = 0;
        const int* list = a.row(si, count);
        const NeighbourLists::Record& at = a.records()[si];
        // Entry e (a later row, sj): the squared distance q, and whether it is within reach of
        // either side and nearer than what it could lower: either object's least clearance, or
        // the part's least at this sample. Looser than that by far more than rounding.
        auto squared = [&](int e, double& q, double& rj) {
          const NeighbourLists::Record& o = a.records()[list[e]];
          const double dx = at.x - o.x, dy = at.y - o.y, dz = at.z - o.z;
          rj = rr[list[e]];
          q = dx * dx + dy * dy + dz * dz;
        };
        auto nearer = [&](int e, double q, double rj) {
          const double limit = std::max(reach + ri + rj, reach + rj + ri), sum = ri + rj;
          const double bound = std::max({mine + sum, least[list[e]] + sum, p.stepSolid + sum,
                                         p.stepPoint + std::max(ri, rj)});
          return (list[e] > si) & (q < limit * limit) & (bound > 0.0) &
                 (q <= bound * bound * (1.0 + 1e-9) + 1e-300);
        };
        auto pair = [&](int e) {
          double q, rj;
          squared(e, q, rj);
          const int sj = list[e], j = order[sj];
          const double d = std::sqrt(q);
          // Each side as its own row would see it.
          const double limitI = reach + ri + rj, limitJ = reach + rj + ri;
          const bool nearI = q < limitI * limitI, nearJ = q < limitJ * limitJ;
          if (nearI) mine = std::min(mine, d - ri - rj);
          if (nearJ) low[j] = std::min(low[j], d - rj - ri);
          // The pair counted once, from its first object f (and its second, s).
          const bool iFirst = i < j;
          if (!(iFirst ? nearI : nearJ)) return;
          const int f = iFirst ? i : j, o = iFirst ? j : i;
          const double rf = iFirst ? ri : rj, ro = iFirst ? rj : ri;
          const double solid = d - rf - ro;
          // The point sense is asymmetric: the larger sphere's surface is nearer the other.
          const bool oLarger = ro >= rf;
          const double point = d - (oLarger ? ro : rf);
          // Where the first object's row meets it: this entry, or i's place in j's row.
          auto where = [&]() -> std::pair<int, int> {
            if (iFirst) return {si, e};
            int c = 0;
            const int* other = a.row(sj, c);
            return {sj, static_cast<int>(std::find(other, other + c, si) - other)};
          };
          keep(p.point, point, oLarger ? f : o, oLarger ? o : f, false, where);
          keep(p.solid, solid, f, o, false, where);
          p.stepPoint = std::min(p.stepPoint, point);
          p.stepSolid = std::min(p.stepSolid, solid);
        };
        // Four entries at a time without a branch each: most groups hold none that could lower
        // anything (the bounds only fall along the row, so testing with the group's first is
        // safe), and the entries of earlier rows are passed over.
        int e = 0;
        for (; e + 4 <= count; e += 4) {
          int hit = 0;
#if defined(__AVX__)
          const __m128i later = _mm_cmpgt_epi32(
              _mm_loadu_si128(reinterpret_cast<const __m128i*>(list + e)), _mm_set1_epi32(si));
          if (_mm_movemask_epi8(later) == 0) continue;
          __m256d ox, oy, oz, ignored;
          simd::loadRecords(a.records().data(), list + e, ox, oy, oz, ignored);
          const __m256d rj =
              _mm256_setr_pd(rr[list[e]], rr[list[e + 1]], rr[list[e + 2]], rr[list[e + 3]]);
          const __m256d lj = _mm256_setr_pd(least[list[e]], least[list[e + 1]], least[list[e + 2]],
                                            least[list[e + 3]]);
          const __m256d ri4 = _mm256_set1_pd(ri);
          const __m256d dx = _mm256_sub_pd(_mm256_set1_pd(at.x), ox);
          const __m256d dy = _mm256_sub_pd(_mm256_set1_pd(at.y), oy);
          const __m256d dz = _mm256_sub_pd(_mm256_set1_pd(at.z), oz);
          const __m256d q = _mm256_add_pd(
              _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
          const __m256d limit =
              _mm256_max_pd(_mm256_add_pd(_mm256_set1_pd(reach + ri), rj),
                            _mm256_add_pd(_mm256_add_pd(_mm256_set1_pd(reach), rj), ri4));
          const __m256d sum = _mm256_add_pd(ri4, rj);
          __m256d bound = _mm256_add_pd(_mm256_max_pd(_mm256_set1_pd(mine), lj), sum);
          bound = _mm256_max_pd(_mm256_add_pd(_mm256_set1_pd(p.stepSolid), sum), bound);
          bound = _mm256_max_pd(_mm256_add_pd(_mm256_set1_pd(p.stepPoint), _mm256_max_pd(rj, ri4)),
                                bound);
          const __m256d within = _mm256_cmp_pd(q, _mm256_mul_pd(limit, limit), _CMP_LT_OQ);
          const __m256d positive = _mm256_cmp_pd(bound, _mm256_setzero_pd(), _CMP_GT_OQ);
          // Looser than the scalar test (1 + 2e-9): the lanes' rounding may differ from it.
          const __m256d closer = _mm256_cmp_pd(
              q,
              _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(bound, bound), _mm256_set1_pd(1.0 + 2e-9)),
                            _mm256_set1_pd(1e-300)),
              _CMP_LE_OQ);
          hit = _mm256_movemask_pd(_mm256_and_pd(_mm256_and_pd(within, positive), closer)) &
                _mm_movemask_ps(_mm_castsi128_ps(later));
#else
          for (int k = 0; k < 4; ++k) {
            double q, rj;
            squared(e + k, q, rj);
            hit |= static_cast<int>(nearer(e + k, q, rj)) << k;
          }
#endif
          for (int k = 0; k < 4; ++k) {
            if (hit & (1 << k)) pair(e + k);
          }
        }
        for (; e < count; ++e) {
          if (list[e] <= si) continue;
          double q, rj;
          squared(e, q, rj);
          if (nearer(e, q, rj)) pair(e);
        }
        int fixedCount = 0;
        const int* cand = m.fixedGrid().candidates(x.row(i).transpose(), fixedCount);
        for (int c = 0; c < fixedCount; ++c) {
          const int k = cand[c];
          if (!m.fixedOfInterest(i, k)) continue;
          const double limit = reach + m.fixedRadius()(k) + ri;
          const double q = (x.row(i) - m.fixedCenter().row(k)).squaredNorm();
          if (q >= limit * limit) continue;
          const double point = std::sqrt(q) - m.fixedRadius()(k);
          const double solid = point - ri;
          mine = std::min(mine, solid);
          auto where = [&]() -> std::pair<int, int> { return {si, count + c}; };
          keep(p.point, point, i, k, true, where);
          keep(p.solid, solid, i, k, true, where);
          p.stepPoint = std::min(p.stepPoint, point);
          p.stepSolid = std::min(p.stepSolid, solid);
        }
        own[i] = mine;
      }
    };
    parallelFor(pool, parts, rows);
    // Each object's least: its own row's and what the other rows lowered (a minimum, in any
    // order the same); the parts' buffers made ready for the next pass.
    parallelFor(pool, Partition::uniform(n, parts.parts()), [&](int begin, int end, int) {
      for (int i = begin; i < end; ++i) {
        double v = own[i];
        for (int part = 0; part < parts.parts(); ++part) {
          v = std::min(v, lowered[part][i]);
          lowered[part][i] = kInf;
        }
        leastOf[i] = v;
        rep.objects[i].minClearance = v;
      }
    });
    Closest point, solid;
    for (int part = 0; part < parts.parts(); ++part) {
      const Part& p = partsOf[part];
      stepPoint = std::min(stepPoint, p.stepPoint);
      stepSolid = std::min(stepSolid, p.stepSolid);
      if (before(p.point, point)) point = p.point;
      if (before(p.solid, solid)) solid = p.solid;
    }
    auto name = [&](int k, bool fixed) { return fixed ? m.fixedName(k) : m.objectName(k); };
    if (point.a >= 0 && (point.value < rep.pointClearance.value || !rep.pointClearance.known()))
      consider(rep.pointClearance, point.value, m.objectName(point.a), name(point.b, point.fixed),
               t);
    if (solid.a >= 0 && (solid.value < rep.solidClearance.value || !rep.solidClearance.known()))
      consider(rep.solidClearance, solid.value, m.objectName(solid.a), name(solid.b, solid.fixed),
               t);
  }

  // min, median, 90th percentile and max of v (reordered) at step t.
  void percentiles(std::vector<Series>& out, std::vector<double>& v, double t) const {
    if (out.empty()) return;
    const size_t last = v.size() - 1;
    auto at = [&](double q) {
      const size_t k = static_cast<size_t>(std::llround(q * last));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      return v[k];
    };
    out[0].add(step, t, *std::min_element(v.begin(), v.end()));
    out[1].add(step, t, at(0.5));
    out[2].add(step, t, at(0.9));
    out[3].add(step, t, *std::max_element(v.begin(), v.end()));
  }

  // The object nearest its limit among those a part of the objects saw at this step (index -1:
  // none), kept as LimitsSummary::Worst keeps it: the first of the largest ratios.
  struct Nearest {
    int i = -1;
    double value = 0.0, limit = 0.0;
    void consider(int object, double v, double l) {
      if (!std::isfinite(l)) return;
      if (i < 0 || v / l > (limit > 0.0 ? value / limit : 0.0)) i = object, value = v, limit = l;
    }
  };
  struct alignas(128) LimitsPart {  // one per part of the objects, on cache lines of its own
    Nearest speed, acceleration;
    bool held = true;
  };
  std::vector<LimitsPart> limitsParts;

  // Object i against its limits at step t.
  void limitsAt(int i, double speed, double control, LimitsPart& part) const {
    const double top = m.maxSpeed()(i), push = m.maxAcceleration()(i);
    part.speed.consider(i, speed, top);
    part.acceleration.consider(i, control, push);
    // The acceleration limit holds to rounding (the nearest admissible control is computed).
    if (!(speed < top) || control > push * (1.0 + 1e-12)) part.held = false;
  }

  // The parts' nearest at step t, merged in order into the run's (the first largest kept).
  void mergeLimits(int parts, double t) {
    LimitsSummary& ls = rep.limits;
    auto merge = [&](LimitsSummary::Worst& w, const Nearest& p) {
      if (p.i < 0) return;
      if (w.object.empty() || p.value / p.limit > w.ratio())
        w = {m.objectName(p.i), t, p.value, p.limit};
    };
    for (int k = 0; k < parts; ++k) {
      merge(ls.speed, limitsParts[k].speed);
      merge(ls.acceleration, limitsParts[k].acceleration);
      ls.held = ls.held && limitsParts[k].held;
    }
  }

  // The evaluation's saturation at step t, and L's rise over the step just taken.
  void saturationAt(const Evaluation& e, double t, double rise) {
    LimitsSummary& ls = rep.limits;
    ls.projected += e.projected;
    const bool now = e.saturated > 0;
    if ((now || lastSaturated) && rise > 0.0) {
      ls.roseWhileSaturated = true;
      ls.maxRiseWhileSaturated = std::max(ls.maxRiseWhileSaturated, rise);
    }
    lastSaturated = now;
    if (!now) return;
    if (ls.saturatedSteps == 0) ls.firstSaturated = t;
    ls.lastSaturated = t;
    ++ls.saturatedSteps;
    ls.saturatedObjectSteps += e.saturated;
    for (int k = 0; k < std::min<int>(e.saturated, Evaluation::kSaturatedNamed); ++k) {
      const int i = e.saturatedObjects[k];
      if (i < 0 || seenSaturated[i]) continue;
      seenSaturated[i] = true;
      ++ls.saturatedObjectCount;
      if (ls.saturatedObjects.size() < LimitsSummary::kSaturatedShown)
        ls.saturatedObjects.push_back(m.objectName(i));
    }
  }

  void liapunov(double t, double L, double dissipation) {
    LiapunovSummary& ls = rep.liapunov;
    rep.series.liapunov.add(step, t, L);
    rep.series.dissipation.add(step, t, -dissipation);
    if (step == 0) {
      ls.initial = L;
    } else {
      const double rise = L - l1;
      if (rise > ls.maxIncrease) {
        ls.maxIncrease = rise;
        ls.maxIncreaseAt = t;
        riseDissipation = 0.5 * (d1 + dissipation);
        riseStep = t - t1;
      }
    }
    if (step >= 2) {
      // dL/dt at the previous step, by central differences, against -sum r^T K r there.
      const double dldt = (L - l2) / (t - t2);
      rep.series.dLdt.add(step - 1, t1, dldt);
      if (std::abs(dldt + d1) > worst) {
        worst = std::abs(dldt + d1);
        ls.certificateResidualAt = t1;
      }
      scale = std::max(scale, d1);
    }
    l2 = l1, t2 = t1, d2 = d1;
    l1 = L, t1 = t, d1 = dissipation;
    ls.final = L;
  }

  // Object i at step t: arrival, its maxima, path, limits and rest.
  void objectAt(int i, double t, const Points& x, const Points& v, double toTarget, double control,
                LimitsPart& part) {
    ObjectResult& o = rep.objects[i];
    const bool inside = toTarget <= m.targetRadius()(i);
    // The stay under way: since when it is inside; leaving ends it.
    if (inside && !o.timeToTarget) o.timeToTarget = t;
    if (!inside && o.timeToTarget) o.timeToTarget.reset(), o.leftTarget = t;
    const double speed = v.row(i).norm();
    o.maxControl = std::max(o.maxControl, control);
    o.maxSpeed = std::max(o.maxSpeed, speed);
    if (step > 0) o.pathLength += (x.row(i) - lastX.row(i)).norm();
    if (m.limited()) limitsAt(i, speed, control, part);
    // At rest outside the target: since when.
    const bool rest =
        !inside && speed < rep.stallTolerance.speed && control < rep.stallTolerance.acceleration;
    if (!rest) {
      restSince[i] = std::nan("");
    } else if (std::isnan(restSince[i])) {
      restSince[i] = t;
      restAt[i] = x.row(i).transpose();
    }
  }

  void observe(const Data& d) {
    const double t = d.t, L = d.now.liapunov;
    const Points &x = d.x, &v = d.v, &u = d.u;
    clearances(t, x, d.neighbours());
    const bool few = n <= kObjectsShownOneByOne;
    if (few) {
      limitsParts.assign(1, LimitsPart{});
      for (int i = 0; i < n; ++i) {
        const double toTarget = (x.row(i) - m.targetCenter().row(i)).norm();
        objectAt(i, t, x, v, toTarget, u.row(i).norm(), limitsParts[0]);
        rep.series.distance[i].add(step, t, toTarget);
        rep.series.controlX[i].add(step, t, u(i, 0));
        rep.series.controlY[i].add(step, t, u(i, 1));
        rep.series.controlZ[i].add(step, t, u(i, 2));
      }
      mergeLimits(1, t);
    } else {
      // In parts of the objects (each object's numbers its own, the limits' nearest merged in
      // order), then the two sets of percentiles side by side.
      distances.resize(n);
      controls.resize(n);
      const Partition parts = Partition::uniform(n, partsFor(pool, n, kClearanceGrain));
      limitsParts.assign(parts.parts(), LimitsPart{});
      parallelFor(pool, parts, [&](int begin, int end, int part) {
        for (int i = begin; i < end; ++i) {
          distances[i] = (x.row(i) - m.targetCenter().row(i)).norm();
          controls[i] = u.row(i).norm();
          objectAt(i, t, x, v, distances[i], controls[i], limitsParts[part]);
        }
      });
      mergeLimits(parts.parts(), t);
      parallelFor(pool, Partition::uniform(2, parts.parts() > 1 ? 2 : 1),
                  [&](int begin, int end, int) {
                    for (int k = begin; k < end; ++k) {
                      if (k == 0) percentiles(rep.series.distancePercentiles, distances, t);
                      if (k == 1) percentiles(rep.series.controlPercentiles, controls, t);
                    }
                  });
    }
    if (m.limited()) saturationAt(d.now, t, step > 0 ? L - l1 : 0.0);
    liapunov(t, L, d.now.dissipation);
    lastX = x;
    lastT = t;
    ++step;
  }

  // Whether L's Hessian in object i's own position has a negative eigenvalue at x: by central
  // differences of -dL/dx_i, the gradient controller's own rows.
  bool saddleAt(const Points& x, int i) const {
    const double h = 1e-3 * m.objectRadius()(i);
    Eigen::Matrix3d hessian;
    Points moved = x;
    for (int b = 0; b < 3; ++b) {
      moved(i, b) = x(i, b) + h;
      const Eigen::Vector3d plus = minusGradientRow(m, moved, i);
      moved(i, b) = x(i, b) - h;
      const Eigen::Vector3d minus = minusGradientRow(m, moved, i);
      moved(i, b) = x(i, b);
      hessian.col(b) = -(plus - minus) / (2.0 * h);
    }
    const Eigen::Matrix3d sym = 0.5 * (hessian + hessian.transpose());
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sym, Eigen::EigenvaluesOnly)
               .eigenvalues()
               .minCoeff() < 0.0;
  }

  Report finish() {
    LiapunovSummary& ls = rep.liapunov;
    ls.monotone = ls.maxIncrease <= kRoundingRise * std::abs(ls.initial);
    ls.certificateResidual = scale > 0.0 ? worst / scale : 0.0;
    // A rise of L under the gradient controller is RK4's local error, C h^5 over a step, beating
    // the dissipation D h of that step. With C from the worst step, the largest step for which
    // C h^5 < D h is h (D h / (rise + D h))^(1/4); half of it, made a whole fraction of the
    // scenario's step so that the samples stay on the same grid, would likely hold.
    // (RK4's only: the adaptive step rejects such rises, but where the limits saturate.)
    if (!ls.monotone && m.controller() == ControllerKind::Gradient && riseStep > 0.0 &&
        m.integrator() == IntegratorKind::Rk4 && !rep.limits.roseWhileSaturated) {
      const double dh = riseDissipation * riseStep;
      const double bound = 0.5 * riseStep * std::pow(dh / (ls.maxIncrease + dh), 0.25);
      const double k = std::ceil(m.step() / bound - 1e-9);
      ls.suggestedStep = m.step() / std::max(2.0, k);
    }
    if (step == 0) return std::move(rep);
    rep.allArrived = true;
    double makespan = 0.0, flowtime = 0.0;
    for (int i = 0; i < n; ++i) {
      ObjectResult& o = rep.objects[i];
      const double straight = (m.targetCenter().row(i) - m.initialState().position.row(i)).norm();
      if (straight > 0.0) o.pathRatio = o.pathLength / straight;
      if (o.timeToTarget) {
        makespan = std::max(makespan, *o.timeToTarget);
        flowtime += *o.timeToTarget;
      }
      o.finalPosition = lastX.row(i).transpose();
      o.finalDistanceToTarget = (o.finalPosition - m.targetCenter().row(i).transpose()).norm();
      o.arrived = o.finalDistanceToTarget <= m.targetRadius()(i);
      rep.allArrived = rep.allArrived && o.arrived;
      if (o.arrived || std::isnan(restSince[i]) || lastT - restSince[i] < rep.stallTolerance.time) {
        continue;
      }
      Stall s;
      s.since = restSince[i];
      s.position = restAt[i];
      s.distanceToTarget = (restAt[i] - m.targetCenter().row(i).transpose()).norm();
      s.saddle = saddleAt(lastX, i);
      o.stalled = s;
    }
    if (rep.allArrived) rep.makespan = makespan, rep.flowtime = flowtime;
    rep.steps = step;
    return std::move(rep);
  }
};

RunMonitor::RunMonitor(const Model& model, long long expectedSteps, ThreadPool* pool)
    : impl_(std::make_unique<Impl>(model, expectedSteps, pool)) {}
RunMonitor::~RunMonitor() = default;

void RunMonitor::observe(const Data& data) {
  impl_->observe(data);
}

Report RunMonitor::finish() {
  return impl_->finish();
}

double RunMonitor::lastClearance() const {
  return impl_->lastSolid;
}

Report analyse(const Model& m, const Trajectory& tr, ThreadPool* pool) {
  RunMonitor monitor(m, std::max(0, tr.samples() - 1), pool);
  // L at each sample by the controller (the local L through the run's lists, at O(n)); the
  // control the stored samples hold.
  Data data(m, pool);
  Points ignored;
  for (int s = 0; s < tr.samples(); ++s) {
    data.t = tr.time[s];
    data.x = tr.position(s);
    data.v = tr.velocity(s);
    data.u = tr.control(s);
    data.now = data.evaluate(data.x, data.v, ignored);
    data.settle();
    monitor.observe(data);
  }
  return monitor.finish();
}

}  // namespace findpath
