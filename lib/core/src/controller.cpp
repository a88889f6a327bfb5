#include "findpath/core/controller.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace findpath {

namespace {

// Lanes of the inner loops: W objects at a time through Eigen's packets, then one at a time.
constexpr int kWide = 8;
// Below this many pair terms per call a second thread costs more than it saves.
constexpr long long kThreadedTerms = 150000;

template <int L>
using Lane = Eigen::Array<double, L, 1>;

template <int L>
Eigen::Map<const Lane<L>> load(const double* p) {
  return Eigen::Map<const Lane<L>>(p);
}

// A parameter that is the same for every pair of the row (no per-pair override).
struct Uniform {
  double value;
  template <int L>
  double at(int) const {
    return value;
  }
  template <int L>
  const Lane<L>& mask(int, const Lane<L>& inv) const {
    return inv;
  }
  template <int L>
  const Lane<L>& active(int, const Lane<L>& w) const {
    return w;
  }
};

// One parameter scaled per antitarget by positive weights (a mesh's share among its cover).
struct Weighted {
  double value;
  const double* w;
  template <int L>
  Lane<L> at(int k) const {
    return value * load<L>(w + k);
  }
  template <int L>
  const Lane<L>& mask(int, const Lane<L>& inv) const {
    return inv;
  }
  template <int L>
  const Lane<L>& active(int, const Lane<L>& distance) const {
    return distance;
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
  const Lane<L> dx = r.xi - load<L>(r.cx + j);
  const Lane<L> dy = r.yi - load<L>(r.cy + j);
  const Lane<L> dz = r.zi - load<L>(r.cz + j);
  const Lane<L> q = dx * dx + dy * dy + dz * dz;
  const Lane<L> rj = load<L>(r.radius + j);
  Lane<L> invIj, invJi;
  if constexpr (Solid) {
    const Lane<L> sum = rj + r.ri;
    const Lane<L> v = 0.5 * (q - sum * sum);
    const Lane<L> inv = v.inverse();
    s.low = s.low.min(bij.template active<L>(j, v));
    invIj = bij.template mask<L>(j, inv);
    invJi = bji.template mask<L>(j, inv);
  } else {
    const Lane<L> vij = 0.5 * (q - rj * rj);
    s.low = s.low.min(bij.template active<L>(j, vij));
    invIj = bij.template mask<L>(j, vij.inverse().eval());
    invJi = bji.template mask<L>(j, (0.5 * (q - r.ri * r.ri)).inverse().eval());
  }
  const Lane<L> a = bij.template at<L>(j) * invIj;
  s.f += a;
  const Lane<L> c =
      a * (r.gi * invIj) + r.sign * (bji.template at<L>(j) * load<L>(r.g + j)) * invJi * invJi;
  s.x += c * dx;
  s.y += c * dy;
  s.z += c * dz;
}

// One fixed antitarget k of object i (eq. 3): W_ik, its share alpha/W of F_i, and the
// coefficient alpha_ik G_i / W_ik^2 of (x_i - c_k) in -dL/dx_i.
template <int L, bool Solid, class A>
inline void fixedTerm(int k, const Row& r, const A& alpha, Sums<L>& s) {
  const Lane<L> dx = r.xi - load<L>(r.cx + k);
  const Lane<L> dy = r.yi - load<L>(r.cy + k);
  const Lane<L> dz = r.zi - load<L>(r.cz + k);
  const Lane<L> q = dx * dx + dy * dy + dz * dz;
  Lane<L> rk = load<L>(r.radius + k);
  if constexpr (Solid) rk += r.ri;
  const Lane<L> w = 0.5 * (q - rk * rk);
  s.low = s.low.min(alpha.template active<L>(k, w));
  const Lane<L> inv = alpha.template mask<L>(k, w.inverse().eval());
  const Lane<L> a = alpha.template at<L>(k) * inv;
  s.f += a;
  const Lane<L> c = a * (r.gi * inv);
  s.x += c * dx;
  s.y += c * dy;
  s.z += c * dz;
}

// Sums over [0, skip) and (skip, end): every antitarget but the object itself or its own target.
template <class Term>
RowSums sumExcept(int skip, int end, Term term) {
  Sums<kWide> wide;
  Sums<1> narrow;
  bool usedWide = false;
  for (auto [b, e] : {std::pair{0, skip}, std::pair{skip + 1, end}}) {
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
  return sumExcept(i, n, [&](int j, auto& s) {
    movingTerm<std::remove_reference_t<decltype(s.f)>::SizeAtCompileTime, Solid>(j, r, bij, bji, s);
  });
}

template <bool Solid, class A>
RowSums fixedSums(int i, int k, const Row& r, const A& alpha) {
  return sumExcept(i, k, [&](int j, auto& s) {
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
    total.add(fixedSums<Solid>(i, m.fixedCount(), fixed, PerPair{p->alphaRow.data()}));
    return total;
  }
  if (m.defaultBeta() > 0.0) {
    total.add(movingSums<Solid>(i, n, moving, Uniform{m.defaultBeta()}, Uniform{m.defaultBeta()}));
  }
  if (m.defaultAlpha() > 0.0) {
    if (m.unitWeights()) {
      total.add(fixedSums<Solid>(i, m.fixedCount(), fixed, Uniform{m.defaultAlpha()}));
    } else {
      total.add(fixedSums<Solid>(i, m.fixedCount(), fixed,
                                 Weighted{m.defaultAlpha(), m.fixedWeight().data()}));
    }
  }
  return total;
}

}  // namespace

Controller::Controller(const Model& model, ThreadPool* pool)
    : model_(model),
      pool_(pool),
      g_(model.objectCount()),
      low_(model.objectCount()),
      f_(model.objectCount()) {}

double Controller::liapunov(const Points& velocity) const {
  return (g_.array() * (1.0 + f_.array())).sum() + 0.5 * velocity.squaredNorm();
}

bool Controller::inDomain() const {
  return low_.size() == 0 || low_.minCoeff() > 0.0;
}

long long Controller::pairTermsPerCall() const {
  const long long n = model_.objectCount();
  const long long moving = model_.defaultBeta() > 0.0 ? n * (n - 1) : 0;
  const long long fixed = model_.defaultAlpha() > 0.0 ? n * (model_.fixedCount() - 1) : 0;
  return moving + fixed;
}

void Controller::rows(const Points& x, Points& out, int begin, int end, double sign) {
  const Model& m = model_;
  const Points& p = m.targetCenter();
  for (int i = begin; i < end; ++i) {
    const Row base{x(i, 0), x(i, 1), x(i, 2), g_(i),    m.objectRadius()(i), sign, nullptr,
                   nullptr, nullptr, nullptr, g_.data()};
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
    // Eq. (4)-(6) without damping: -(x_i - p_i)(1 + F_i) + the avoidance sums.
    for (int a = 0; a < 3; ++a)
      out(i, a) = -(x(i, a) - p(i, a)) * (1.0 + r.sums(0)) + r.sums(1 + a);
    low_(i) = r.low;
    f_(i) = r.sums(0);
  }
}

void Controller::compute(const Points& x, Points& out, double sign) {
  const int n = model_.objectCount();
  out.resize(n, 3);
  // G_i of section V.C.4, needed by every row's moving terms.
  g_ = 0.5 * (x - model_.targetCenter()).rowwise().squaredNorm();
  const int parts =
      pool_ != nullptr && pairTermsPerCall() >= kThreadedTerms ? std::min(pool_->size(), n) : 1;
  if (parts <= 1) {
    rows(x, out, 0, n, sign);
    return;
  }
  pool_->run(parts, [&](int t) { rows(x, out, n * t / parts, n * (t + 1) / parts, sign); });
}

void Controller::minusGradient(const Points& position, Points& out) {
  compute(position, out, 1.0);
}

Eigen::Vector3d Controller::minusGradientRow(const Points& x, int i) {
  g_ = 0.5 * (x - model_.targetCenter()).rowwise().squaredNorm();
  row_.resize(model_.objectCount(), 3);
  rows(x, row_, i, i + 1, 1.0);
  return row_.row(i).transpose();
}

void Controller::accelerations(const Points& position, const Points& velocity, Points& u) {
  compute(position, u, model_.controller() == ControllerKind::Gradient ? 1.0 : -1.0);
  u.array() -= model_.convergence().array() * velocity.array();
}

}  // namespace findpath
