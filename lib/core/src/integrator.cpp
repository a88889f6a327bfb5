#include "findpath/core/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "findpath/core/rk4.hpp"

namespace findpath {

namespace {

// L may not rise along the gradient controller and rises little along the paper's: a run whose L
// grows past this multiple of L(0) has diverged, although its numbers may still be finite.
constexpr double kDivergedGrowth = 100.0;
// The adaptive step's tolerances: relative, and absolute in units of the scene's size.
constexpr double kRelativeTolerance = 1e-6, kAbsoluteTolerance = 1e-6;
// A rise of L beyond this fraction of L(0) is not rounding (as metrics.cpp counts it).
constexpr double kCertificateSlack = 1e-12;
// Below this many objects a second thread costs the stages' arithmetic more than it saves.
constexpr int kThreadedRows = 2000;

// Dormand and Prince's 5(4) pair (J. Comp. Appl. Math. 6, 1980): a, the 5th-order weights (the
// last row of a, first same as last) and the 4th-order ones for the error.
constexpr double kA[7][6] = {
    {0, 0, 0, 0, 0, 0},
    {1.0 / 5, 0, 0, 0, 0, 0},
    {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
    {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
constexpr double kB4[7] = {5179.0 / 57600, 0,       7571.0 / 16695, 393.0 / 640, -92097.0 / 339200,
                           187.0 / 2100,   1.0 / 40};

}  // namespace

Integrator::Integrator(const Model& model, ThreadPool* pool)
    : model_(model), pool_(pool), controller_(model, pool) {
  x_ = model.initialState().position;
  v_ = model.initialState().velocity;
  // The stages are written in parts, each by one thread: sized once.
  for (Points* p : {&xs_, &vs_, &v2_, &v3_, &k2_, &k3_, &k4_, &xn_, &vn_, &un_, &errorShare_[0],
                    &errorShare_[1]})
    p->resize(x_.rows(), 3);
  for (Points& p : kx_) p.resize(x_.rows(), 3);
  for (Points& p : kv_) p.resize(x_.rows(), 3);
  controller_.accelerations(x_, v_, u_);
  l_ = controller_.liapunov(v_);
  limit_ = kDivergedGrowth * l_;
  h_ = model.step();
  const Eigen::Vector3d lo = x_.colwise().minCoeff().transpose().cwiseMin(
      model.targetCenter().colwise().minCoeff().transpose());
  const Eigen::Vector3d hi = x_.colwise().maxCoeff().transpose().cwiseMax(
      model.targetCenter().colwise().maxCoeff().transpose());
  scale_ = std::max(1.0, (hi - lo).norm());
}

Integrator::~Integrator() = default;

std::string Integrator::advanceTo(double t1) {
  if (!(t1 > t_)) return {};
  const std::string why =
      model_.integrator() == IntegratorKind::Rk4 ? rk4Step(t1 - t_, t1) : adaptiveTo(t1);
  return why;
}

bool Integrator::split() const {
  return pool_ != nullptr && pool_->size() > 1 && model_.objectCount() >= kThreadedRows;
}

// f(part, begin, end) over ranges of the objects that together cover them, split among the
// pool's threads where the scene is large enough to pay for it; returns how many parts. Each
// object's numbers come from its own rows alone, so the bits are the same for any split.
int Integrator::inParts(const std::function<void(int, int, int)>& f) {
  const int n = model_.objectCount();
  const int parts = split() ? std::min(pool_->size(), n) : 1;
  if (parts <= 1) {
    f(0, 0, n);
    return 1;
  }
  pool_->run(parts, [&](int t) { f(t, n * t / parts, n * (t + 1) / parts); });
  return parts;
}

// One step of classical RK4; k1 = (v, a(x, v)) is already known: the control at the state.
std::string Integrator::rk4Step(double h, double t1) {
  Controller& c = controller_;
  // Large scenes in parts of the objects; small ones as whole matrices (the same operations on
  // each element, without the blocks' cost at a few objects).
  const bool split = this->split();
  auto stage = [&](double a, const Points& dx, const Points& dv, Points& x, Points& v) {
    if (!split) {
      x = x_ + a * h * dx;
      v = v_ + a * h * dv;
      return;
    }
    inParts([&](int, int b, int e) {
      x.middleRows(b, e - b) = x_.middleRows(b, e - b) + a * h * dx.middleRows(b, e - b);
      v.middleRows(b, e - b) = v_.middleRows(b, e - b) + a * h * dv.middleRows(b, e - b);
    });
  };
  stage(0.5, v_, u_, xs_, v2_);
  c.accelerations(xs_, v2_, k2_);
  stage(0.5, v2_, k2_, xs_, v3_);
  c.accelerations(xs_, v3_, k3_);
  stage(1.0, v3_, k3_, xs_, vs_);
  c.accelerations(xs_, vs_, k4_);
  if (!split) {
    xn_ = x_ + (h / 6.0) * (v_ + 2.0 * v2_ + 2.0 * v3_ + vs_);
    vn_ = v_ + (h / 6.0) * (u_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  } else {
    inParts([&](int, int b, int e) {
      const int len = e - b;
      xn_.middleRows(b, len) = x_.middleRows(b, len) +
                               (h / 6.0) * (v_.middleRows(b, len) + 2.0 * v2_.middleRows(b, len) +
                                            2.0 * v3_.middleRows(b, len) + vs_.middleRows(b, len));
      vn_.middleRows(b, len) = v_.middleRows(b, len) +
                               (h / 6.0) * (u_.middleRows(b, len) + 2.0 * k2_.middleRows(b, len) +
                                            2.0 * k3_.middleRows(b, len) + k4_.middleRows(b, len));
    });
  }
  c.accelerations(xn_, vn_, un_);
  bool finite = true;
  if (!split) {
    finite = xn_.allFinite() && vn_.allFinite() && un_.allFinite();
  } else {
    finite_.assign(pool_->size(), 1);
    const int parts = inParts([&](int t, int b, int e) {
      const int len = e - b;
      finite_[t] = xn_.middleRows(b, len).allFinite() && vn_.middleRows(b, len).allFinite() &&
                   un_.middleRows(b, len).allFinite();
    });
    finite = std::all_of(finite_.begin(), finite_.begin() + parts,
                         [](unsigned char f) { return f != 0; });
  }
  const double l = c.liapunov(vn_);
  ++stats_.steps;
  stats_.smallestStep = stats_.steps == 1 ? h : std::min(stats_.smallestStep, h);
  if (!finite || !c.inDomain() || !(l <= limit_)) {
    return describeFailure(model_, xn_, vn_, t1);
  }
  x_.swap(xn_);
  v_.swap(vn_);
  u_.swap(un_);
  l_ = l;
  t_ = t1;
  return {};
}

// Dormand-Prince 5(4) to t1, as many steps as the error and the certificate allow, the last
// one shortened to land on t1. A step is rejected, and taken again shorter, where the error
// estimate exceeds the tolerance, where the state leaves D(L) or stops being finite, or (under
// the gradient controller, whose L must never rise) where L rises beyond rounding.
std::string Integrator::adaptiveTo(double t1) {
  Controller& c = controller_;
  const int n = model_.objectCount();
  const bool gradient = model_.controller() == ControllerKind::Gradient;
  const double slack = kCertificateSlack * std::abs(limit_ / kDivergedGrowth);
  const double floor = 1e-12 * std::max(1.0, t1);
  while (t_ < t1) {
    const bool last = t_ + h_ >= t1 * (1.0 - 1e-15);
    const double h = last ? t1 - t_ : h_;
    // Stage 0 is the state itself: (v, u).
    auto kx = [&](int s) -> const Points& { return s == 0 ? v_ : kx_[s]; };
    auto kv = [&](int s) -> const Points& { return s == 0 ? u_ : kv_[s]; };
    for (int s = 1; s < 7; ++s) {
      inParts([&](int, int b, int e) {
        auto xn = xn_.middleRows(b, e - b);
        auto vn = vn_.middleRows(b, e - b);
        xn = x_.middleRows(b, e - b);
        vn = v_.middleRows(b, e - b);
        for (int j = 0; j < s; ++j) {
          if (kA[s][j] == 0.0) continue;
          xn += (h * kA[s][j]) * kx(j).middleRows(b, e - b);
          vn += (h * kA[s][j]) * kv(j).middleRows(b, e - b);
        }
        kx_[s].middleRows(b, e - b) = vn;
      });
      c.accelerations(xn_, vn_, kv_[s]);
    }
    // xn_, vn_ is the 5th-order solution (the last stage's point), kv_[6] the control there.
    // Each element's share of the error norm in parts, summed in one fixed order after.
    finite_.assign(pool_ ? pool_->size() : 1, 1);
    const int parts = inParts([&](int t, int b, int e) {
      const int len = e - b;
      for (int part = 0; part < 2; ++part) {
        const Points& y0 = part == 0 ? x_ : v_;
        const Points& y1 = part == 0 ? xn_ : vn_;
        auto err = errorShare_[part].middleRows(b, len);
        err.setZero();
        for (int s = 0; s < 7; ++s) {
          const double b5 = s < 6 ? kA[6][s] : 0.0;  // the 5th-order weights: the last row of a
          if (b5 != kB4[s])
            err += (h * (b5 - kB4[s])) * (part == 0 ? kx(s) : kv(s)).middleRows(b, len);
        }
        const auto tol = (kAbsoluteTolerance * scale_ +
                          kRelativeTolerance * y0.middleRows(b, len)
                                                   .cwiseAbs()
                                                   .cwiseMax(y1.middleRows(b, len).cwiseAbs())
                                                   .array());
        err = (err.array() / tol).square().matrix();
      }
      finite_[t] = xn_.middleRows(b, len).allFinite() && vn_.middleRows(b, len).allFinite() &&
                   kv_[6].middleRows(b, len).allFinite();
    });
    double err = errorShare_[0].sum() + errorShare_[1].sum();
    err = std::sqrt(err / (6.0 * n));
    const bool finite = std::all_of(finite_.begin(), finite_.begin() + parts,
                                    [](unsigned char f) { return f != 0; }) &&
                        std::isfinite(err);
    const double l = c.liapunov(vn_);
    const bool certified = finite && c.inDomain() && (!gradient || l <= l_ + slack);
    if (finite && err <= 1.0 && certified) {
      x_.swap(xn_);
      v_.swap(vn_);
      u_.swap(kv_[6]);
      l_ = l;
      t_ = last ? t1 : t_ + h;
      ++stats_.steps;
      stats_.smallestStep = stats_.steps == 1 ? h : std::min(stats_.smallestStep, h);
      // The next step from the error; a landing step's shortening does not carry over.
      const double grow = err > 0.0 ? std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0) : 5.0;
      if (!last || h >= h_) h_ = std::min(h * grow, 10.0 * model_.step());
      continue;
    }
    if (finite && err > 1.0) {
      ++stats_.rejectedForError;
      h_ = h * std::clamp(0.9 * std::pow(err, -0.2), 0.2, 0.9);
    } else {
      ++stats_.rejectedForCertificate;
      h_ = 0.5 * h;
    }
    if (h_ < floor) {
      std::ostringstream why;
      why << "at t = " << t_ << " s the adaptive step fell below " << floor
          << " s: L or the state could not be kept in D(L) ("
          << (finite ? describeFailure(model_, xn_, vn_, t_ + h) : "it stopped being finite")
          << ")";
      return why.str();
    }
  }
  return {};
}

}  // namespace findpath
