#include "findpath/core/controller.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <functional>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "findpath/core/braking.hpp"
#include "records_simd.hpp"

namespace findpath {

namespace {

// Lanes of the inner loops: W objects at a time through Eigen's packets, then one at a time.
constexpr int kWide = 8;

template <int L>
using Lane = Eigen::Array<double, L, 1>;

template <int L>
Eigen::Map<const Lane<L>> load(const double* p) {
  return Eigen::Map<const Lane<L>>(p);
}

// A parameter with no per-pair zeros: every pair is avoided, so 1/W is kept as it is and W or V
// is the pair's own.
struct EveryPairAvoided {
  template <int L>
  const Lane<L>& mask(int, const Lane<L>& inv) const {
    return inv;
  }
  template <int L>
  const Lane<L>& active(int, const Lane<L>& w) const {
    return w;
  }
};

// A parameter that is the same for every pair of the row (no per-pair override).
struct Uniform : EveryPairAvoided {
  double value;
  explicit Uniform(double v) : value(v) {}
  template <int L>
  double at(int) const {
    return value;
  }
};

// One parameter scaled per antitarget by positive weights (a mesh's share among its cover).
struct Weighted : EveryPairAvoided {
  double value;
  const double* w;
  Weighted(double v, const double* weights) : value(v), w(weights) {}
  template <int L>
  Lane<L> at(int k) const {
    return value * load<L>(w + k);
  }
};

// Per-pair parameters; a pair whose parameter is 0 contributes nothing, even where its W or V is
// 0 (the object may stand on an obstacle it does not avoid), so 1/W is masked rather than scaled.
struct PerPair {
  const double* p;
  template <int L>
  Eigen::Map<const Lane<L>> at(int j) const {
    return load<L>(p + j);
  }
  template <int L>
  Lane<L> mask(int j, const Lane<L>& inv) const {
    return (load<L>(p + j) > 0.0).select(inv, 0.0);
  }
  // W or V where the pair is avoided, +inf where it is not (so it cannot leave D(L)).
  template <int L>
  Lane<L> active(int j, const Lane<L>& w) const {
    return (load<L>(p + j) > 0.0).select(w, std::numeric_limits<double>::infinity());
  }
};

template <int L>
struct Sums {
  Lane<L> f = Lane<L>::Zero();  // sum of alpha/W or beta/V: F_i
  Lane<L> x = Lane<L>::Zero();  // sum of coefficient * (x_i - c)
  Lane<L> y = Lane<L>::Zero();
  Lane<L> z = Lane<L>::Zero();
  // Smallest W_ik or V_ij of an avoided pair: <= 0 means the state has left D(L).
  Lane<L> low = Lane<L>::Constant(std::numeric_limits<double>::infinity());
  // One term: a into F_i, and c (x_i - c) into the avoidance sum.
  template <class Along>
  void add(const Lane<L>& a, const Lane<L>& c, const Along& d) {
    f += a;
    x += c * d.x;
    y += c * d.y;
    z += c * d.z;
  }
};

// x_i - c for L antitargets from index j of the columns cx, cy, cz, and its squared length q.
template <int L>
struct Offset {
  Lane<L> x, y, z, q;
  Offset(double xi, double yi, double zi, const double* cx, const double* cy, const double* cz,
         int j)
      : x(xi - load<L>(cx + j)),
        y(yi - load<L>(cy + j)),
        z(zi - load<L>(cz + j)),
        q(x * x + y * y + z * z) {}
};

// A row's sums (F_i, then the three components of the avoidance sum) and its smallest W or V.
struct RowSums {
  Eigen::Array4d sums = Eigen::Array4d::Zero();
  double low = std::numeric_limits<double>::infinity();
  void add(const RowSums& o) {
    sums += o.sums;
    low = std::min(low, o.low);
  }
};

// What every pair of row i reads: object i's own numbers and the other side's arrays.
struct Row {
  double xi, yi, zi, gi, ri, sign;
  const double *cx, *cy, *cz, *radius, *g;
};

// One moving antitarget j of object i (eq. 3): V_ij and V_ji, their share of F_i, and the
// coefficient of (x_i - x_j) in -dL/dx_i: beta_ij G_i / V_ij^2 + sign * beta_ji G_j / V_ji^2.
template <int L, bool Solid, class Bij, class Bji>
inline void movingTerm(int j, const Row& r, const Bij& bij, const Bji& bji, Sums<L>& s) {
  const Offset<L> o(r.xi, r.yi, r.zi, r.cx, r.cy, r.cz, j);
  const Lane<L> rj = load<L>(r.radius + j);
  Lane<L> invIj, invJi;
  if constexpr (Solid) {
    const Lane<L> sum = rj + r.ri;
    const Lane<L> v = 0.5 * (o.q - sum * sum);
    const Lane<L> inv = v.inverse();
    s.low = s.low.min(bij.template active<L>(j, v));
    invIj = bij.template mask<L>(j, inv);
    invJi = bji.template mask<L>(j, inv);
  } else {
    const Lane<L> vij = 0.5 * (o.q - rj * rj);
    s.low = s.low.min(bij.template active<L>(j, vij));
    invIj = bij.template mask<L>(j, vij.inverse().eval());
    invJi = bji.template mask<L>(j, (0.5 * (o.q - r.ri * r.ri)).inverse().eval());
  }
  const Lane<L> a = bij.template at<L>(j) * invIj;
  const Lane<L> c =
      a * (r.gi * invIj) + r.sign * (bji.template at<L>(j) * load<L>(r.g + j)) * invJi * invJi;
  s.add(a, c, o);
}

// One fixed antitarget k of object i (eq. 3): W_ik, its share alpha/W of F_i, and the
// coefficient alpha_ik G_i / W_ik^2 of (x_i - c_k) in -dL/dx_i.
template <int L, bool Solid, class A>
inline void fixedTerm(int k, const Row& r, const A& alpha, Sums<L>& s) {
  const Offset<L> o(r.xi, r.yi, r.zi, r.cx, r.cy, r.cz, k);
  Lane<L> rk = load<L>(r.radius + k);
  if constexpr (Solid) rk += r.ri;
  const Lane<L> w = 0.5 * (o.q - rk * rk);
  s.low = s.low.min(alpha.template active<L>(k, w));
  const Lane<L> inv = alpha.template mask<L>(k, w.inverse().eval());
  const Lane<L> a = alpha.template at<L>(k) * inv;
  const Lane<L> c = a * (r.gi * inv);
  s.add(a, c, o);
}

// Sums over [begin, skip) and (skip, end): every antitarget but the object itself or its own
// target (skip outside the range: all of it).
// flatten: every Eigen kernel of the terms inlined into this loop. GCC stopped inlining some
// of them once this file grew (the global controller at n = 2000 fell from 1.03 billion pair
// terms per second to 0.29, each lane's sum a call).
template <class Term>
[[gnu::flatten]] RowSums sumExcept(int begin, int skip, int end, Term term) {
  Sums<kWide> wide;
  Sums<1> narrow;
  bool usedWide = false;
  const int cut = std::clamp(skip, begin, end);
  for (auto [b, e] : {std::pair{begin, cut}, std::pair{std::max(begin, skip + 1), end}}) {
    int j = b;
    for (; j + kWide <= e; j += kWide, usedWide = true) term(j, wide);
    for (; j < e; ++j) term(j, narrow);
  }
  RowSums out;
  out.sums << narrow.f(0), narrow.x(0), narrow.y(0), narrow.z(0);
  out.low = narrow.low(0);
  // Small scenes never fill a wide lane: skip its reduction, which would cost more than the terms.
  if (usedWide) {
    out.sums += Eigen::Array4d(wide.f.sum(), wide.x.sum(), wide.y.sum(), wide.z.sum());
    out.low = std::min(out.low, wide.low.minCoeff());
  }
  return out;
}

template <bool Solid, class Bij, class Bji>
RowSums movingSums(int i, int n, const Row& r, const Bij& bij, const Bji& bji) {
  return sumExcept(0, i, n, [&](int j, auto& s) {
    movingTerm<std::remove_reference_t<decltype(s.f)>::SizeAtCompileTime, Solid>(j, r, bij, bji, s);
  });
}

// Fixed antitargets [begin, end) but object i's own target.
template <bool Solid, class A>
RowSums fixedSums(int i, int begin, int end, const Row& r, const A& alpha) {
  return sumExcept(begin, i, end, [&](int j, auto& s) {
    fixedTerm<std::remove_reference_t<decltype(s.f)>::SizeAtCompileTime, Solid>(j, r, alpha, s);
  });
}

template <bool Solid>
RowSums rowSums(const Model& m, int i, const Row& moving, const Row& fixed) {
  const int n = m.objectCount();
  RowSums total;
  if (const Model::RowParams* p = m.rowParams(i)) {
    total.add(
        movingSums<Solid>(i, n, moving, PerPair{p->betaRow.data()}, PerPair{p->betaCol.data()}));
    total.add(fixedSums<Solid>(i, 0, m.fixedCount(), fixed, PerPair{p->alphaRow.data()}));
    return total;
  }
  if (m.defaultBeta() > 0.0) {
    total.add(movingSums<Solid>(i, n, moving, Uniform{m.defaultBeta()}, Uniform{m.defaultBeta()}));
  }
  if (m.defaultAlpha() > 0.0) {
    // Where the other targets are not avoided, only the obstacles are.
    const int from = m.targetsAvoided() ? 0 : n;
    if (m.unitWeights()) {
      total.add(fixedSums<Solid>(i, from, m.fixedCount(), fixed, Uniform{m.defaultAlpha()}));
    } else {
      total.add(fixedSums<Solid>(i, from, m.fixedCount(), fixed,
                                 Weighted{m.defaultAlpha(), m.fixedWeight().data()}));
    }
  }
  return total;
}

// The local L (liapunov.hpp): a term alpha psi(W) G_i with psi(W) = (1 - W/W_R)^3 / W below
// W_R = R (2 rho + R) / 2, the W at which the two surfaces are R apart, and 0 beyond. Its
// share of F_i is alpha psi(W), and of -dL/dx_i the coefficient alpha G_i (-psi'(W)) of
// (x_i - c), with -psi'(W) = (1 - W/W_R)^2 (1 + 2 W/W_R) / W^2.
template <int L>
Lane<L> atLeastZero(const Lane<L>& a) {
  return a.max(0.0);
}

// Four lanes of doubles for the local L's uniform rows, loaded straight from the lists' records
// (no gather through memory): AVX registers where the build has them, else plain arrays. Each
// operation is IEEE's lane by lane, and min and max take their operands in Eigen's order
// (pmin(a, b) = b < a ? b : a), so every path gives Eigen's bits.
using Record = NeighbourLists::Record;
#if defined(__AVX__)
struct Quad {
  __m256d v;
  Quad() = default;
  Quad(__m256d a) : v(a) {}                 // NOLINT: a register is a Quad
  Quad(double a) : v(_mm256_set1_pd(a)) {}  // NOLINT: a scalar is broadcast, as Eigen does
  friend Quad operator+(Quad a, Quad b) { return _mm256_add_pd(a.v, b.v); }
  friend Quad operator-(Quad a, Quad b) { return _mm256_sub_pd(a.v, b.v); }
  friend Quad operator*(Quad a, Quad b) { return _mm256_mul_pd(a.v, b.v); }
  friend Quad operator/(Quad a, Quad b) { return _mm256_div_pd(a.v, b.v); }
  friend Quad min(Quad a, Quad b) { return _mm256_min_pd(b.v, a.v); }
  friend Quad atLeastZero(Quad a) { return _mm256_max_pd(_mm256_setzero_pd(), a.v); }
  // Eigen's predux: (a0 + a2) + (a1 + a3).
  double sum() const {
    const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
  }
  double least() const {
    const __m128d h = _mm_min_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_min_sd(h, _mm_unpackhi_pd(h, h)));
  }
  // Lane k of each from records[index[k]]: four loads and a 4x4 transpose in registers.
  static void load(const Record* rec, const int* index, Quad& x, Quad& y, Quad& z, Quad& g) {
    simd::loadRecords(rec, index, x.v, y.v, z.v, g.v);
  }
  static Quad load(const double* a, const int* index) {
    return _mm256_set_pd(a[index[3]], a[index[2]], a[index[1]], a[index[0]]);
  }
};
#else
struct Quad {
  double v[4];
  Quad() = default;
  Quad(double a) : v{a, a, a, a} {}  // NOLINT: a scalar is broadcast, as Eigen does
  template <class Op>
  static Quad each(Quad a, Quad b, Op op) {
    Quad o;
    for (int k = 0; k < 4; ++k) o.v[k] = op(a.v[k], b.v[k]);
    return o;
  }
  friend Quad operator+(Quad a, Quad b) { return each(a, b, std::plus<>()); }
  friend Quad operator-(Quad a, Quad b) { return each(a, b, std::minus<>()); }
  friend Quad operator*(Quad a, Quad b) { return each(a, b, std::multiplies<>()); }
  friend Quad operator/(Quad a, Quad b) { return each(a, b, std::divides<>()); }
  friend Quad min(Quad a, Quad b) {
    return each(a, b, [](double p, double q) { return std::min(p, q); });
  }
  friend Quad atLeastZero(Quad a) {
    return each(a, 0.0, [](double p, double q) { return std::max(p, q); });
  }
  double sum() const { return (v[0] + v[2]) + (v[1] + v[3]); }
  double least() const {  // in the AVX path's order: min_pd(a, b) = a < b ? a : b
    auto lower = [](double a, double b) { return a < b ? a : b; };
    return lower(lower(v[0], v[2]), lower(v[1], v[3]));
  }
  static void load(const Record* rec, const int* index, Quad& x, Quad& y, Quad& z, Quad& g) {
    for (int k = 0; k < 4; ++k) {
      const Record& o = rec[index[k]];
      x.v[k] = o.x, y.v[k] = o.y, z.v[k] = o.z, g.v[k] = o.value;
    }
  }
  static Quad load(const double* a, const int* index) {
    Quad o;
    for (int k = 0; k < 4; ++k) o.v[k] = a[index[k]];
    return o;
  }
};
#endif

// T: Eigen's lanes or a Quad, with the same operations in the same order. invWr = 1 / W_R.
template <class T>
inline void barrier(const T& w, const T& invWr, T& psi, T& dpsi) {
  const T inv = 1.0 / w;
  const T ratio = w * invWr;  // W / W_R
  const T t = atLeastZero(T(1.0 - ratio));
  const T t2 = t * t;
  psi = t2 * t * inv;
  // Left to right: a padding lane's t = 0 makes every product an exact 0, where inv^2 would
  // underflow (a slow assist on every such lane).
  dpsi = t2 * (1.0 + 2.0 * ratio) * inv * inv;
}

// 1 / W_R for avoided radius rho: W_R = R (2 rho + R) / 2.
template <class T>
inline T inverseReach(const T& rho, double range) {
  return 1.0 / (0.5 * range * (2.0 * rho + range));
}

// What row i reads of its neighbours, gathered into contiguous arrays (within reach only).
struct Neighbours {
  std::vector<double> x, y, z, r, g, p, q;  // p: beta_ij or alpha_ik; q: beta_ji
  int count = 0;
  void clear() { count = 0; }
  void add(double xj, double yj, double zj, double rj, double gj, double pj, double qj) {
    if (count + kWide > static_cast<int>(x.size())) {
      for (auto* v : {&x, &y, &z, &r, &g, &p, &q}) v->resize(2 * (count + kWide));
    }
    x[count] = xj, y[count] = yj, z[count] = zj, r[count] = rj, g[count] = gj, p[count] = pj;
    q[count] = qj;
    ++count;
  }
  // The entries at `index` (len of them) of the sorted swarm's records and radii, the pair
  // parameters left for the caller.
  void gather(const int* index, int len, const NeighbourLists& a) {
    if (len + kWide > static_cast<int>(x.size())) {
      for (auto* v : {&x, &y, &z, &r, &g, &p, &q}) v->resize(2 * (len + kWide));
    }
    const NeighbourLists::Record* rec = a.records().data();
    for (int e = 0; e < len; ++e) {
      const NeighbourLists::Record& o = rec[index[e]];
      x[e] = o.x, y[e] = o.y, z[e] = o.z, g[e] = o.value, r[e] = a.r()[index[e]];
    }
    count = len;
  }
};

struct LocalRow {
  double xi, yi, zi, gi, ri, sign, range;
};

template <int L, bool Solid>
inline void localMovingTerm(int j, const LocalRow& r, const Neighbours& nb, Sums<L>& s) {
  const Offset<L> o(r.xi, r.yi, r.zi, nb.x.data(), nb.y.data(), nb.z.data(), j);
  const Lane<L> rj = load<L>(nb.r.data() + j);
  const Lane<L> bij = load<L>(nb.p.data() + j), bji = load<L>(nb.q.data() + j);
  // Avoided radii: V_ij keeps A_i's centre out of rho_ij, V_ji A_j's out of rho_ji.
  const Lane<L> rhoIj = Solid ? (rj + r.ri).eval() : rj;
  const Lane<L> rhoJi = Solid ? (rj + r.ri).eval() : Lane<L>::Constant(r.ri);
  const Lane<L> vij = 0.5 * (o.q - rhoIj * rhoIj), vji = 0.5 * (o.q - rhoJi * rhoJi);
  Lane<L> psiIj, dIj, psiJi, dJi;
  barrier<Lane<L>>(vij, inverseReach<Lane<L>>(rhoIj, r.range), psiIj, dIj);
  barrier<Lane<L>>(vji, inverseReach<Lane<L>>(rhoJi, r.range), psiJi, dJi);
  const auto onIj = bij > 0.0, onJi = bji > 0.0;
  s.low = s.low.min(onIj.select(vij, std::numeric_limits<double>::infinity()));
  const Lane<L> a = onIj.select(bij * psiIj, 0.0);
  const Lane<L> c = onIj.select(bij * r.gi * dIj, 0.0) +
                    r.sign * onJi.select(bji * load<L>(nb.g.data() + j) * dJi, 0.0);
  s.add(a, c, o);
}

template <int L, bool Solid>
inline void localFixedTerm(int k, const LocalRow& r, const Neighbours& nb, Sums<L>& s) {
  const Offset<L> o(r.xi, r.yi, r.zi, nb.x.data(), nb.y.data(), nb.z.data(), k);
  Lane<L> rho = load<L>(nb.r.data() + k);
  if constexpr (Solid) rho += r.ri;
  const Lane<L> w = 0.5 * (o.q - rho * rho);
  Lane<L> psi, d;
  barrier<Lane<L>>(w, inverseReach<Lane<L>>(rho, r.range), psi, d);
  const Lane<L> alpha = load<L>(nb.p.data() + k);
  const auto on = alpha > 0.0;
  s.low = s.low.min(on.select(w, std::numeric_limits<double>::infinity()));
  const Lane<L> a = on.select(alpha * psi, 0.0);
  const Lane<L> c = on.select(alpha * r.gi * d, 0.0);
  s.add(a, c, o);
}

template <bool Moving, bool Solid>
RowSums localSums(const LocalRow& r, const Neighbours& nb) {
  return sumExcept(0, -1, nb.count, [&](int j, auto& s) {
    constexpr int L = std::remove_reference_t<decltype(s.f)>::SizeAtCompileTime;
    if constexpr (Moving) {
      localMovingTerm<L, Solid>(j, r, nb, s);
    } else {
      localFixedTerm<L, Solid>(j, r, nb, s);
    }
  });
}

// Row r's moving terms where every pair has the same beta (no pair override), over its list
// (sorted positions, len of them) four at a time, the last four filled up with `far`, a padding
// record. A neighbour beyond reach, or a padding lane, adds exact zeros (the barrier and its
// derivative vanish there): no mask is needed. beta multiplies the row's sums once, at the end.
// EqualRadii: every object has row i's radius, so r_j is not loaded and 1/W_R is the row's (the
// same bits: r_j + r_i and the rest are computed from the same numbers).
// Plus: the gradient controller (sign +1, G_i + G_j), else the paper's (G_i - G_j).
template <bool Solid, bool EqualRadii, bool Plus>
[[gnu::flatten]] RowSums uniformSums(const LocalRow& r, const NeighbourLists& lists,
                                     const int* list, int len, int far, double beta) {
  const Record* rec = lists.records().data();
  const double* radius = lists.r().data();
  // 1/W_R of V_ij (A_i's centre kept out of rho_ij), where it is the same for every lane, and of
  // V_ji under point avoidance (rho_ji = r_i).
  const double ownInvWr = inverseReach(Solid ? r.ri + r.ri : r.ri, r.range);
  Quad f = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;
  Quad low = std::numeric_limits<double>::infinity();
  auto four = [&](const int* index) {
    Quad x, y, z, gj;
    Quad::load(rec, index, x, y, z, gj);
    const Quad dx = r.xi - x, dy = r.yi - y, dz = r.zi - z;
    const Quad q = dx * dx + dy * dy + dz * dz;
    const Quad rj = EqualRadii ? Quad(r.ri) : Quad::load(radius, index);
    Quad c;
    if constexpr (Solid) {
      // One sphere of radius r_i + r_j for both V_ij and V_ji: one barrier.
      const Quad rho = rj + r.ri;
      const Quad v = 0.5 * (q - rho * rho);
      Quad psi, d;
      barrier<Quad>(v, EqualRadii ? Quad(ownInvWr) : inverseReach(rho, r.range), psi, d);
      low = min(low, v);
      f = f + psi;
      c = d * (Plus ? r.gi + gj : r.gi - gj);
    } else {
      const Quad vij = 0.5 * (q - rj * rj), vji = 0.5 * (q - r.ri * r.ri);
      Quad psiIj, dIj, psiJi, dJi;
      const Quad invIj = EqualRadii ? Quad(ownInvWr) : inverseReach(rj, r.range);
      barrier<Quad>(vij, invIj, psiIj, dIj);
      barrier<Quad>(vji, ownInvWr, psiJi, dJi);
      low = min(low, vij);
      f = f + psiIj;
      c = Plus ? r.gi * dIj + gj * dJi : r.gi * dIj - gj * dJi;
    }
    sx = sx + c * dx;
    sy = sy + c * dy;
    sz = sz + c * dz;
  };
  int e = 0;
  for (; e + 4 <= len; e += 4) four(list + e);
  if (e < len) {
    int last[4];
    for (int k = 0; k < 4; ++k) last[k] = e + k < len ? list[e + k] : far;
    four(last);
  }
  RowSums out;
  out.sums << beta * f.sum(), beta * sx.sum(), beta * sy.sum(), beta * sz.sum();
  out.low = low.least();
  return out;
}

// f(std::true_type) or f(std::false_type): a run-time flag as a compile-time constant.
template <class F>
decltype(auto) withFlag(bool flag, F&& f) {
  return flag ? f(std::true_type{}) : f(std::false_type{});
}

// uniformSums for the run's kind: solid or point, equal radii or not, gradient or paper. Direct
// calls, which the compiler inlines (through a table of pointers the swap ran 1.27 times slower).
RowSums uniformRow(const LocalRow& r, const NeighbourLists& lists, const int* list, int len,
                   int far, double beta, bool solid, bool equal) {
  return withFlag(solid, [&](auto s) {
    return withFlag(equal, [&](auto e) {
      return withFlag(r.sign > 0.0, [&](auto plus) {
        return uniformSums<decltype(s)::value, decltype(e)::value, decltype(plus)::value>(
            r, lists, list, len, far, beta);
      });
    });
  });
}

// Row i's fixed antitargets within reach, from the model's grid (candidates: fixed antitargets,
// ascending), added to r; returns how many terms.
int fixedRow(const Model& m, const LocalRow& row, int i, Neighbours& fixed, RowSums& r) {
  fixed.clear();
  int count = 0;
  const int* cand = m.fixedGrid().candidates(Eigen::Vector3d(row.xi, row.yi, row.zi), count);
  for (int c = 0; c < count; ++c) {
    const int k = cand[c];
    if (k == i) continue;
    const double alpha = m.alpha(i, k);
    if (!(alpha > 0.0)) continue;
    const double dx = row.xi - m.fixedCenter()(k, 0), dy = row.yi - m.fixedCenter()(k, 1),
                 dz = row.zi - m.fixedCenter()(k, 2);
    const double reach = row.range + m.fixedRadius()(k) + (m.solid() ? row.ri : 0.0);
    if (dx * dx + dy * dy + dz * dz >= reach * reach) continue;
    fixed.add(m.fixedCenter()(k, 0), m.fixedCenter()(k, 1), m.fixedCenter()(k, 2),
              m.fixedRadius()(k), 0.0, alpha, 0.0);
  }
  if (fixed.count == 0) return 0;
  r.add(m.solid() ? localSums<false, true>(row, fixed) : localSums<false, false>(row, fixed));
  return fixed.count;
}

// -dA_i/dx_i (1 + F_i) along one axis, e = x_i - p_i: -e (1 + F_i) for G_i (eq. 4-6), or with the
// bounded attraction's weight w_i (limits.hpp) where weights are given.
inline double ownTerm(double e, const double* weight, int i, double f) {
  return weight ? -(e * weight[i]) * (1.0 + f) : -e * (1.0 + f);
}

// Rows [begin, end) of the global L (eq. 4-6 without damping) at positions x with G: into out,
// and each row's smallest W or V (low) and F_i (f).
void globalRows(const Model& m, const Points& x, const Eigen::VectorXd& g, const double* weight,
                Points& out, Eigen::VectorXd& low, Eigen::VectorXd& f, int begin, int end,
                double sign) {
  const Points& p = m.targetCenter();
  for (int i = begin; i < end; ++i) {
    const Row base{x(i, 0), x(i, 1), x(i, 2), g(i),    m.objectRadius()(i), sign, nullptr,
                   nullptr, nullptr, nullptr, g.data()};
    Row moving = base;
    moving.cx = x.col(0).data();
    moving.cy = x.col(1).data();
    moving.cz = x.col(2).data();
    moving.radius = m.objectRadius().data();
    Row fixed = base;
    fixed.cx = m.fixedCenter().col(0).data();
    fixed.cy = m.fixedCenter().col(1).data();
    fixed.cz = m.fixedCenter().col(2).data();
    fixed.radius = m.fixedRadius().data();
    const RowSums r =
        m.solid() ? rowSums<true>(m, i, moving, fixed) : rowSums<false>(m, i, moving, fixed);
    // Eq. (4)-(6) without damping: -(x_i - p_i)(1 + F_i) + the avoidance sums (the bounded
    // attraction's gradient is w_i (x_i - p_i)).
    for (int a = 0; a < 3; ++a)
      out(i, a) = ownTerm(x(i, a) - p(i, a), weight, i, r.sums(0)) + r.sums(1 + a);
    low(i) = r.low;
    f(i) = r.sums(0);
  }
}

// Rows of the local L worth a thread of their own (each some tens of neighbour terms).
constexpr long long kLocalRowGrain = 1000;
// Pair terms of the global L worth a thread of their own.
constexpr long long kGlobalTermGrain = 75000;
// How many objects ahead a pass in the objects' order asks for the line of a sorted row.
constexpr int kAhead = 16;
// Objects of gyroscopic steering worth a thread (each a scan of its neighbour list).
constexpr long long kGyroscopicGrain = 1000;

}  // namespace

// One per thread, each on cache lines of its own: rows write their counts here all the time.
struct alignas(128) Controller::Scratch {
  Neighbours moving, fixed;
  long long terms = 0;
};

Controller::Controller(const Model& model, NeighbourLists* lists, ThreadPool* pool)
    : model_(model),
      lists_(lists),
      pool_(pool),
      g_(model.objectCount()),
      low_(model.objectCount()),
      f_(model.objectCount()),
      scratch_(pool ? pool->size() : 1) {
  const Eigen::VectorXd& rad = model.objectRadius();
  equalRadii_ = rad.size() > 0 && (rad.array() == rad(0)).all();
}

Controller::~Controller() = default;

void Controller::localRows(int begin, int end, double sign, Scratch& sc) {
  const Model& m = model_;
  const double range = m.interactionRange();
  const NeighbourLists& a = *lists_;
  const std::vector<int>& order = a.order();
  const bool fixedAny = !m.fixedGrid().empty();
  const bool anyParams = m.hasRowParams();
  // Rows in cell order: neighbouring rows read the same part of the sorted arrays.
  // Each row's own numbers from the sorted arrays too, and its results into them: read and
  // written in order, they stream from the cache of the thread that wrote them, where the
  // arrays of objects (x, the targets, u) would cost a transfer of a line for each number of a
  // random object (at 100,000 objects, from memory).
  const NeighbourLists::Record* rec = a.records().data();
  const int far = m.objectCount();  // a padding record
  for (int si = begin; si < end; ++si) {
    const LocalRow row{rec[si].x, rec[si].y, rec[si].z, rec[si].value, a.r()[si], sign, range};
    const Model::RowParams* params = anyParams ? m.rowParams(order[si]) : nullptr;
    RowSums r;
    if (m.defaultBeta() > 0.0 || params) {
      int len = 0;
      const int* list = a.row(si, len);
      sc.terms += len;
      if (params) {
        sc.moving.gather(list, len, a);
        for (int e = 0; e < len; ++e) {
          const int j = order[list[e]];
          sc.moving.p[e] = params->betaRow(j);
          sc.moving.q[e] = params->betaCol(j);
        }
        // Pair overrides: each pair's own betas, 0 masked out.
        r = m.solid() ? localSums<true, true>(row, sc.moving)
                      : localSums<true, false>(row, sc.moving);
      } else {
        r = uniformRow(row, a, list, len, far, m.defaultBeta(), m.solid(), equalRadii_);
      }
    }
    if (fixedAny) sc.terms += fixedRow(m, row, order[si], sc.fixed, r);
    sortedRows_[si] = SortedRow{{r.sums(1), r.sums(2), r.sums(3)}, r.low, r.sums(0)};
  }
}

void Controller::rows(const Points& x, Points& out, int begin, int end, double sign) {
  globalRows(model_, x, g_, weights(), out, low_, f_, begin, end, sign);
}

long long Controller::compute(const Points& x, Points& out, double sign, const Points* velocity) {
  const int n = model_.objectCount();
  out.resize(n, 3);
  // G_i of section V.C.4 (or the bounded attraction A_i and its weight w_i, limits.hpp), needed
  // by every row's moving terms.
  const bool bounded = model_.accelerationLimited();
  if (bounded) weight_.resize(n);
  auto gOf = [&](int begin, int end) {
    g_.segment(begin, end - begin) = 0.5 * (x.middleRows(begin, end - begin) -
                                            model_.targetCenter().middleRows(begin, end - begin))
                                               .rowwise()
                                               .squaredNorm();
    if (!bounded) return;
    const Eigen::VectorXd& knee = model_.attractionKnee();
    for (int i = begin; i < end; ++i) {
      const double e2 = 2.0 * g_(i);
      weight_(i) = std::isfinite(knee(i)) ? 1.0 / std::sqrt(1.0 + e2 / (knee(i) * knee(i))) : 1.0;
      g_(i) = attractionTerm(e2, knee(i));
    }
  };
  if (model_.local()) {
    // Neighbours from lists built from a grid, rebuilt when objects have moved far enough; G in
    // the lists' first pass over the objects, in the same parts.
    const int parts = partsFor(pool_, n, kLocalRowGrain);
    g_.resize(n);
    lists_->update(x, model_.objectRadius(), pool_, parts, &g_, gOf);
    for (Scratch& sc : scratch_) sc.terms = 0;
    // The rows in parts of equal work, written in sorted order, then u in the objects' order, in
    // parts of the objects (threads writing rows of random objects would share cache lines):
    // the own term (eq. 4-6), the rows' sums and the damping where asked.
    sortedRows_.resize(n);
    parallelFor(pool_, lists_->work(),
                [&](int begin, int end, int t) { localRows(begin, end, sign, scratch_[t]); });
    const std::vector<int>& rank = lists_->rank();
    const Points& p = model_.targetCenter();
    const Points& k = model_.convergence();
    const double* weight = weights();
    parallelFor(pool_, Partition::uniform(n, parts), [&](int begin, int end, int) {
      for (int i = begin; i < end; ++i) {
        // The rows of random positions: asked for some objects ahead, so that their lines come
        // from memory while the objects before them are done (at 100,000 objects this pass
        // otherwise waits on one miss an object).
        if (i + kAhead < end) {
          const SortedRow* ahead = &sortedRows_[rank[i + kAhead]];
          __builtin_prefetch(ahead);  // a row's two lines, where it straddles two
          __builtin_prefetch(&ahead->f);
        }
        const SortedRow& o = sortedRows_[rank[i]];
        for (int a = 0; a < 3; ++a) {
          const double u = ownTerm(x(i, a) - p(i, a), weight, i, o.f) + o.sums[a];
          out(i, a) = velocity ? u - k(i, a) * (*velocity)(i, a) : u;
        }
        low_(i) = o.low;
        f_(i) = o.f;
      }
    });
    long long terms = 0;
    for (const Scratch& sc : scratch_) terms += sc.terms;
    return terms;
  }
  g_.resize(n);
  gOf(0, n);
  const long long perRow = std::max(1LL, model_.globalPairTerms() / std::max(1, n));
  parallelFor(pool_, n, (kGlobalTermGrain + perRow - 1) / perRow,
              [&](int begin, int end, int) { rows(x, out, begin, end, sign); });
  if (velocity) out.array() -= model_.convergence().array() * velocity->array();
  return model_.globalPairTerms();
}

void Controller::follow(const Points& position) {
  const Model& m = model_;
  // The lists follow the positions wherever a stage reads them; the local L's rows update them
  // themselves, with G.
  if (lists_ && !m.local() && m.gyroscopic() > 0.0) {
    lists_->update(position, m.objectRadius(), pool_,
                   partsFor(pool_, m.objectCount(), kLocalRowGrain));
  }
}

long long Controller::unlimited(const Points& position, const Points& velocity, Points& u) {
  const Model& m = model_;
  // -K r within the pass in the objects' order after the rows (u_i - K_i r_i, as a pass of its
  // own would give).
  const long long terms =
      compute(position, u, m.controller() == ControllerKind::Gradient ? 1.0 : -1.0, &velocity);
  if (m.gyroscopic() > 0.0) {
    gyroscopicSteering(m, *lists_, pool_, position, velocity, gyro_);
    u += gyro_;
  }
  return terms;
}

Evaluation Controller::accelerations(const Points& position, const Points& velocity, Points& u) {
  const Model& m = model_;
  follow(position);
  if (m.braking()) return braking(position, velocity, u);
  if (m.limited()) return limited(position, velocity, u);
  Evaluation e;
  e.pairTerms = unlimited(position, velocity, u);
  e.liapunov = (g_.array() * (1.0 + f_.array())).sum() + 0.5 * velocity.squaredNorm();
  e.inDomain = low_.size() == 0 || low_.minCoeff() > 0.0;
  e.dissipation = (velocity.array().square() * m.convergence().array()).sum();
  return e;
}

long long Controller::control(const Points& position, const Points& velocity, Points& u) {
  follow(position);
  // The limits' construction computes its sums in the pass that gives u.
  if (model_.braking()) return braking(position, velocity, u).pairTerms;
  if (model_.limited()) return limited(position, velocity, u).pairTerms;
  return unlimited(position, velocity, u);
}

// The construction of limits.hpp under top speeds alone: the rows' -dL/dx_i, then per object
// u_i = rows_i / c_i - K_i r_i (+ gyroscopic steering); in parts of the objects, each object's
// numbers its own, their sums added in the objects' order (the same bits for any pool).
Evaluation Controller::limited(const Points& x, const Points& r, Points& u) {
  const Model& m = model_;
  const int n = m.objectCount();
  Evaluation e;
  e.pairTerms = compute(x, rows_, 1.0, nullptr);
  const bool turned = m.gyroscopic() > 0.0;
  if (turned) gyroscopicSteering(m, *lists_, pool_, x, r, gyro_);
  u.resize(n, 3);
  shares_.resize(n, 3);  // K_i, the dissipation's share, the speed's room
  parallelFor(pool_, n, kLocalRowGrain, [&](int begin, int end, int) {
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3d ri = r.row(i).transpose();
      const double s = ri.squaredNorm();
      const double top = m.maxSpeed()(i), eta = m.speedBarrier()(i);
      shares_(i, 2) = eta > 0.0 ? (top * top - s) / (top * top) : 1.0;
      const double c = speedSlope(s, top, eta);
      shares_(i, 0) = kineticTerm(s, top, eta);
      const Eigen::Vector3d minusQ = rows_.row(i).transpose();
      const Eigen::Vector3d k = m.convergence().row(i).transpose();
      Eigen::Vector3d nominal = minusQ / c - k.cwiseProduct(ri);
      if (turned) nominal += gyro_.row(i).transpose();
      u.row(i) = nominal.transpose();
      shares_(i, 1) = minusQ.dot(ri) - c * ri.dot(nominal);
    }
  });
  // No control is limited here: nothing is projected, nothing saturates.
  double kinetic = 0.0, room = 1.0;
  for (int i = 0; i < n; ++i) {
    kinetic += shares_(i, 0);
    e.dissipation += shares_(i, 1);
    room = std::min(room, shares_(i, 2));
  }
  e.liapunov = (g_.array() * (1.0 + f_.array())).sum() + kinetic;
  // D(L) now also asks every limited object to stay below its top speed.
  e.inDomain = (low_.size() == 0 || low_.minCoeff() > 0.0) && room > 0.0;
  return e;
}

Eigen::Vector3d minusGradientRow(const Model& m, const Points& x, int i) {
  Eigen::VectorXd g = 0.5 * (x - m.targetCenter()).rowwise().squaredNorm();
  // The bounded attraction where accelerations are limited (limits.hpp).
  Eigen::VectorXd w;
  const double* weight = nullptr;
  if (m.accelerationLimited()) {
    w.resize(m.objectCount());
    for (int j = 0; j < m.objectCount(); ++j) {
      const double e2 = 2.0 * g(j), knee = m.attractionKnee()(j);
      w(j) = std::isfinite(knee) ? 1.0 / std::sqrt(1.0 + e2 / (knee * knee)) : 1.0;
      g(j) = attractionTerm(e2, knee);
    }
    weight = w.data();
  }
  if (!m.local()) {
    Points out(m.objectCount(), 3);
    Eigen::VectorXd low(m.objectCount()), f(m.objectCount());
    globalRows(m, x, g, weight, out, low, f, i, i + 1, 1.0);
    return out.row(i).transpose();
  }
  // One row at O(n), without touching the lists a run's calls share.
  const Eigen::VectorXd& rad = m.objectRadius();
  const double range = m.interactionRange();
  const LocalRow row{x(i, 0), x(i, 1), x(i, 2), g(i), rad(i), 1.0, range};
  const Model::RowParams* params = m.rowParams(i);
  Neighbours moving, fixed;
  for (int j = 0; j < m.objectCount(); ++j) {
    const double dx = row.xi - x(j, 0), dy = row.yi - x(j, 1), dz = row.zi - x(j, 2);
    const double reach = range + rad(i) + rad(j);
    if (j == i || dx * dx + dy * dy + dz * dz >= reach * reach) continue;
    moving.add(x(j, 0), x(j, 1), x(j, 2), rad(j), g(j),
               params ? params->betaRow(j) : m.defaultBeta(),
               params ? params->betaCol(j) : m.defaultBeta());
  }
  RowSums r = m.solid() ? localSums<true, true>(row, moving) : localSums<true, false>(row, moving);
  fixedRow(m, row, i, fixed, r);
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k)
    out(k) = ownTerm(x(i, k) - m.targetCenter()(i, k), weight, i, r.sums(0)) + r.sums(1 + k);
  return out;
}

// See controller.hpp for the rule. Neighbours within rho_i come from the run's lists, fixed
// antitargets from the model's grid: O(n), each object's row by one thread in the lists' order.
void gyroscopicSteering(const Model& m, const NeighbourLists& lists, ThreadPool* pool,
                        const Points& x, const Points& v, Points& out) {
  const int n = m.objectCount();
  const Eigen::VectorXd& rad = m.objectRadius();
  const Eigen::VectorXd& rho = m.gyroscopicReach();
  const double solid = m.solid() ? 1.0 : 0.0;
  out.setZero(n, 3);
  parallelFor(pool, n, kGyroscopicGrain, [&](int begin, int end, int) {
    for (int si = begin; si < end; ++si) {
      const int i = lists.order()[si];
      const Eigen::Vector3d xi = x.row(i).transpose();
      const Eigen::Vector3d e = xi - m.targetCenter().row(i).transpose();
      const double e2 = e.squaredNorm();
      if (!(e2 > 0.0)) continue;
      double best = rho(i);  // the nearest avoided gap below rho_i
      Eigen::Vector3d toward = Eigen::Vector3d::Zero();
      auto consider = [&](double cx, double cy, double cz, double radius) {
        const double dx = cx - xi(0), dy = cy - xi(1), dz = cz - xi(2);
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double within = best + radius + solid * rad(i);  // no nearer unless d < within
        if (!(d2 < within * within) || !(d2 > 0.0)) return;
        const double dist = std::sqrt(d2);
        const double gap = std::max(0.0, dist - radius - solid * rad(i));
        if (gap < best) best = gap, toward = Eigen::Vector3d(dx, dy, dz) / dist;
      };
      const Model::RowParams* params = m.rowParams(i);
      if (n > 1 && (params || m.defaultBeta() > 0.0)) {
        int len = 0;
        const int* list = lists.row(si, len);
        for (int k = 0; k < len; ++k) {
          const int s = list[k];
          const int j = lists.order()[s];
          if (!((params ? params->betaRow(j) : m.defaultBeta()) > 0.0)) continue;
          const NeighbourLists::Record& o = lists.records()[s];
          consider(o.x, o.y, o.z, lists.r()[s]);
        }
      }
      int count = 0;
      const int* cand = m.fixedGrid().candidates(xi, count);
      for (int c = 0; c < count; ++c) {
        const int k = cand[c];
        if (m.alpha(i, k) > 0.0)
          consider(m.fixedCenter()(k, 0), m.fixedCenter()(k, 1), m.fixedCenter()(k, 2),
                   m.fixedRadius()(k));
      }
      if (best >= rho(i)) continue;
      const double w = (1.0 - best / rho(i)) * (1.0 - best / rho(i));
      const double rp = 2.0 * m.targetRadius()(i);
      const double tau = e2 / (e2 + rp * rp);
      const Eigen::Vector3d d = -e / std::sqrt(e2);
      const Eigen::Vector3d up =
          std::abs(d.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
      const Eigen::Vector3d k = -(up - up.dot(d) * d).normalized();
      const Eigen::Vector3d away = toward.cross(d);
      const Eigen::Vector3d axis = away + (1.0 - away.norm()) * k;
      const double len = axis.norm();
      if (!(len > 1e-12)) continue;
      const Eigen::Vector3d omega = (m.gyroscopic() * w * tau / len) * axis;
      out.row(i) = omega.cross(v.row(i).transpose()).transpose();
    }
  });
}

}  // namespace findpath
