#include "findpath/core/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "findpath/core/rk4.hpp"
#include "stages.hpp"

namespace findpath {

namespace {

// L may not rise along the gradient controller and rises little along the paper's: a run whose L
// grows past this multiple of L(0) has diverged, although its numbers may still be finite.
constexpr double kDivergedGrowth = 100.0;
// The adaptive step's tolerances: relative, and absolute in units of the scene's size.
constexpr double kRelativeTolerance = 1e-6, kAbsoluteTolerance = 1e-6;
// A rise of L beyond this fraction of L(0) is not rounding (as metrics.cpp counts it).
constexpr double kCertificateSlack = 1e-12;
// After a step the certificate rejected, the steps are bounded by half that step, the bound
// grown by this factor with every accepted step until it reaches the largest step (kNoCap: no
// bound).
constexpr double kCertificateProbe = 1.2;
constexpr double kNoCap = std::numeric_limits<double>::infinity();
// Objects of a stage's arithmetic worth a thread of their own (below, whole-matrix arithmetic:
// the same operations on each element, without the parts' cost at a few objects).
constexpr long long kStageGrain = 1000;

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


// f(begin, end, part) over the parts of the objects parallelFor gives the stages' arithmetic;
// returns how many parts (1: the caller takes whole matrices). Each object's numbers come from
// its own rows alone, so the bits are the same for any split.
int inPartsOf(ThreadPool* pool, int n, const std::function<void(int, int, int)>& f) {
  const Partition parts = Partition::uniform(n, partsFor(pool, n, kStageGrain));
  parallelFor(pool, parts, f);
  return parts.parts();
}

// One step of classical RK4; k1 = (v, a(x, v)) is already known: the control at the state.
StepFailure rk4Step(const Model& model, Data& d, double h, double t1) {
  ThreadPool* pool = d.pool();
  StageBuffers& buf = d.stages();
  Stepping& st = d.stepping;
  auto inParts = [&](const std::function<void(int, int, int)>& f) {
    return inPartsOf(pool, model.objectCount(), f);
  };
  const Points &x0 = d.x, &v0 = d.v, &u0 = d.u;
  // Large scenes in parts of the objects; small ones as whole matrices (the same operations on
  // each element, without the parts' cost at a few objects).
  const bool split = partsFor(pool, model.objectCount(), kStageGrain) > 1;
  auto stage = [&](double a, const Points& dx, const Points& dv, Points& x, Points& v) {
    if (!split) {
      x = x0 + a * h * dx;
      v = v0 + a * h * dv;
      return;
    }
    inParts([&](int b, int e, int) {
      x.middleRows(b, e - b) = x0.middleRows(b, e - b) + a * h * dx.middleRows(b, e - b);
      v.middleRows(b, e - b) = v0.middleRows(b, e - b) + a * h * dv.middleRows(b, e - b);
    });
  };
  stage(0.5, v0, u0, buf.xs, buf.v2);
  d.control(buf.xs, buf.v2, buf.k2);
  stage(0.5, buf.v2, buf.k2, buf.xs, buf.v3);
  d.control(buf.xs, buf.v3, buf.k3);
  stage(1.0, buf.v3, buf.k3, buf.xs, buf.vs);
  d.control(buf.xs, buf.vs, buf.k4);
  if (!split) {
    buf.xn = x0 + (h / 6.0) * (v0 + 2.0 * buf.v2 + 2.0 * buf.v3 + buf.vs);
    buf.vn = v0 + (h / 6.0) * (u0 + 2.0 * buf.k2 + 2.0 * buf.k3 + buf.k4);
  } else {
    inParts([&](int b, int e, int) {
      const int len = e - b;
      buf.xn.middleRows(b, len) = x0.middleRows(b, len) +
                               (h / 6.0) * (v0.middleRows(b, len) + 2.0 * buf.v2.middleRows(b, len) +
                                            2.0 * buf.v3.middleRows(b, len) + buf.vs.middleRows(b, len));
      buf.vn.middleRows(b, len) = v0.middleRows(b, len) +
                               (h / 6.0) * (u0.middleRows(b, len) + 2.0 * buf.k2.middleRows(b, len) +
                                            2.0 * buf.k3.middleRows(b, len) + buf.k4.middleRows(b, len));
    });
  }
  const Evaluation e = d.evaluate(buf.xn, buf.vn, buf.un);
  bool finite = true;
  if (!split) {
    finite = buf.xn.allFinite() && buf.vn.allFinite() && buf.un.allFinite();
  } else {
    buf.finite.assign(pool->size(), 1);
    const int parts = inParts([&](int b, int end, int t) {
      const int len = end - b;
      buf.finite[t] = buf.xn.middleRows(b, len).allFinite() && buf.vn.middleRows(b, len).allFinite() &&
                   buf.un.middleRows(b, len).allFinite();
    });
    finite = std::all_of(buf.finite.begin(), buf.finite.begin() + parts,
                         [](unsigned char f) { return f != 0; });
  }
  ++st.stats.steps;
  st.stats.smallestStep = st.stats.steps == 1 ? h : std::min(st.stats.smallestStep, h);
  if (!finite || !e.inDomain || !(e.liapunov <= st.limit)) {
    return diagnoseFailure(model, buf.xn, buf.vn, t1, {false, std::max(d.now.saturated, e.saturated)});
  }
  d.x.swap(buf.xn);
  d.v.swap(buf.vn);
  d.u.swap(buf.un);
  d.now = e;
  d.t = t1;
  d.settle();
  return {};
}

// Dormand-Prince 5(4) to t1, as many steps as the error and the certificate allow, the last
// one shortened to land on t1. A step is rejected, and taken again shorter, where the error
// estimate exceeds the tolerance, where the state leaves D(L) or stops being finite, or (under
// the gradient controller, whose L must never rise) where L rises beyond rounding.
StepFailure adaptiveTo(const Model& model, Data& d, double t1,
                       const std::function<bool(double)>& stepped) {
  ThreadPool* pool = d.pool();
  StageBuffers& buf = d.stages();
  Stepping& st = d.stepping;
  auto inParts = [&](const std::function<void(int, int, int)>& f) {
    return inPartsOf(pool, model.objectCount(), f);
  };
  const int n = model.objectCount();
  const bool gradient = model.controller() == ControllerKind::Gradient;
  const double slack = kCertificateSlack * std::abs(st.limit / kDivergedGrowth);
  const double floor = 1e-12 * std::max(1.0, t1);
  Evaluation atStage6;
  while (d.t < t1) {
    const bool last = d.t + st.h >= t1 * (1.0 - 1e-15);
    const double h = last ? t1 - d.t : st.h;
    // Stage 0 is the state itself: (v, u).
    auto kx = [&](int s) -> const Points& { return s == 0 ? d.v : buf.kx[s]; };
    auto kv = [&](int s) -> const Points& { return s == 0 ? d.u : buf.kv[s]; };
    for (int s = 1; s < 7; ++s) {
      // x + sum_j (h a_sj) k_j, element by element in that order (as whole-matrix passes would
      // add them, without contraction), a block of each column at a time so that the terms are
      // added in the cache rather than in a pass over memory each.
      double c[6];
      const double *sx[6], *sv[6];
      int terms = 0;
      for (int j = 0; j < s; ++j) {
        if (kA[s][j] == 0.0) continue;
        c[terms] = h * kA[s][j];
        sx[terms] = kx(j).data();
        sv[terms] = kv(j).data();
        ++terms;
      }
      inParts([&](int b, int e, int) {
        constexpr int kBlock = 256;
        for (int a = 0; a < 3; ++a) {
          for (int lo = a * n + b, end = a * n + e; lo < end; lo += kBlock) {
            const int len = std::min(kBlock, end - lo);
            double* xn = buf.xn.data() + lo;
            double* vn = buf.kx[s].data() + lo;  // the stage's velocity is its k for x
            std::copy_n(d.x.data() + lo, len, xn);
            std::copy_n(d.v.data() + lo, len, vn);
            for (int j = 0; j < terms; ++j) {
              const double cj = c[j];
              const double *kxj = sx[j] + lo, *kvj = sv[j] + lo;
              for (int k = 0; k < len; ++k) {
                xn[k] += cj * kxj[k];
                vn[k] += cj * kvj[k];
              }
            }
          }
        }
      });
      // Only the last stage's point, the step's 5th-order solution, is judged.
      if (s < 6) {
        d.control(buf.xn, buf.kx[s], buf.kv[s]);
      } else {
        atStage6 = d.evaluate(buf.xn, buf.kx[s], buf.kv[s]);
      }
    }
    // buf.xn, buf.kx[6] is the 5th-order solution (the last stage's point), buf.kv[6] the control there.
    // Each element's share of the error norm in parts, summed in one fixed order after.
    buf.finite.assign(pool ? pool->size() : 1, 1);
    const int parts = inParts([&](int b, int e, int t) {
      const int len = e - b;
      for (int part = 0; part < 2; ++part) {
        const Points& y0 = part == 0 ? d.x : d.v;
        const Points& y1 = part == 0 ? buf.xn : buf.kx[6];
        auto err = buf.errorShare[part].middleRows(b, len);
        err.setZero();
        for (int s = 0; s < 7; ++s) {
          const double b5 = s < 6 ? kA[6][s] : 0.0;  // the 5th-order weights: the last row of a
          if (b5 != kB4[s])
            err += (h * (b5 - kB4[s])) * (part == 0 ? kx(s) : kv(s)).middleRows(b, len);
        }
        const auto tol = (kAbsoluteTolerance * st.scale +
                          kRelativeTolerance * y0.middleRows(b, len)
                                                   .cwiseAbs()
                                                   .cwiseMax(y1.middleRows(b, len).cwiseAbs())
                                                   .array());
        err = (err.array() / tol).square().matrix();
      }
      buf.finite[t] = buf.xn.middleRows(b, len).allFinite() && buf.kx[6].middleRows(b, len).allFinite() &&
                   buf.kv[6].middleRows(b, len).allFinite();
    });
    double err = buf.errorShare[0].sum() + buf.errorShare[1].sum();
    err = std::sqrt(err / (6.0 * n));
    const bool finite = std::all_of(buf.finite.begin(), buf.finite.begin() + parts,
                                    [](unsigned char f) { return f != 0; }) &&
                        std::isfinite(err);
    const double l = atStage6.liapunov;
    // Where the limits saturate (limits.hpp) L may rise, by at most what the saturated shares
    // say: that rise (with room for its change over the step) is not the step's error.
    const double saturated = 1.5 * h * std::max(d.now.saturationRise, atStage6.saturationRise);
    const bool certified =
        finite && atStage6.inDomain && (!gradient || l <= d.now.liapunov + slack + saturated);
    if (finite && err <= 1.0 && certified) {
      d.x.swap(buf.xn);
      d.v.swap(buf.kx[6]);  // the old velocities: no stage reads buf.kx[6] before writing it
      d.u.swap(buf.kv[6]);
      d.now = atStage6;
      d.t = last ? t1 : d.t + h;
      ++st.stats.steps;
      st.stats.smallestStep = st.stats.steps == 1 ? h : std::min(st.stats.smallestStep, h);
      // The next step from the error; a landing step's shortening does not carry over.
      const double grow = err > 0.0 ? std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0) : 5.0;
      if (!last || h >= st.h) st.h = std::min({h * grow, 10.0 * model.step(), st.certificateCap});
      // Where the certificate rejected a step, its limit moves slowly with the state: grow
      // back towards it gently (the bound grows 1.2x with every accepted step, landing steps
      // included) rather than by the error's factor of up to 5, which would be
      // rejected again (a limited 10,000-object swap had 4 of 10 attempts rejected so).
      if (std::isfinite(st.certificateCap)) {
        st.certificateCap *= kCertificateProbe;
        if (st.certificateCap >= 10.0 * model.step()) st.certificateCap = kNoCap;
      }
      // Between grid points a signal may stop the run (the state is then no sample).
      if (!last && stepped && stepped(d.t)) return {};
      continue;
    }
    if (finite && err > 1.0) {
      ++st.stats.rejectedForError;
      st.h = h * std::clamp(0.9 * std::pow(err, -0.2), 0.2, 0.9);
    } else {
      ++st.stats.rejectedForCertificate;
      st.h = 0.5 * h;
      // A landing step's remnant says little of the step the state allows.
      if (!last) st.certificateCap = st.h;
    }
    if (st.h < floor) {
      StepFailure f;
      if (finite) {
        f = diagnoseFailure(model, buf.xn, buf.kx[6], d.t + h,
                            {false, std::max(d.now.saturated, atStage6.saturated)});
      }
      std::ostringstream why;
      why << "at t = " << d.t << " s the adaptive step fell below " << floor
          << " s: L or the state could not be kept in D(L) ("
          << (finite ? f.what : "it stopped being finite") << ")";
      f.kind = StepFailure::Kind::StepVanished;
      f.t = d.t;
      f.what = why.str();
      return f;
    }
  }
  d.settle();
  return {};
}


// The scene's size: the box of the start and the targets.
double sceneScale(const Model& model, const Points& x) {
  const Eigen::Vector3d lo = x.colwise().minCoeff().transpose().cwiseMin(
      model.targetCenter().colwise().minCoeff().transpose());
  const Eigen::Vector3d hi = x.colwise().maxCoeff().transpose().cwiseMax(
      model.targetCenter().colwise().maxCoeff().transpose());
  return std::max(1.0, (hi - lo).norm());
}

void requireOwnModel(const Model& model, const Data& data) {
  if (&model != &data.model())
    throw std::invalid_argument("findpath: a Data steps with the Model it was made from");
}

}  // namespace

double nextGridTime(const Model& model, double t) {
  const double h = model.step();
  double s = std::floor(t / h + 0.5);
  if (s * h <= t * (1.0 + 1e-15)) s += 1.0;
  const double next = s * h;
  if (t < model.duration() && next >= model.duration() * (1.0 - 1e-15)) return model.duration();
  return next;
}

void reset(const Model& model, Data& data) {
  requireOwnModel(model, data);
  data = Data(model, data.pool());
  data.evaluateState();
  data.settle();
  data.stepping = Stepping{};
  data.stepping.limit = kDivergedGrowth * data.now.liapunov;
  data.stepping.h = model.step();
  data.stepping.scale = sceneScale(model, data.x);
}

StepFailure integrateTo(const Model& model, Data& data, double t1, IntegratorKind kind,
                        const std::function<bool(double)>& stepped) {
  requireOwnModel(model, data);
  if (!(t1 > data.t)) return {};
  return kind == IntegratorKind::Rk4 ? rk4Step(model, data, t1 - data.t, t1)
                                     : adaptiveTo(model, data, t1, stepped);
}

StepFailure step(const Model& model, Data& data, IntegratorKind kind) {
  return integrateTo(model, data, nextGridTime(model, data.t), kind);
}

StepFailure step(const Model& model, Data& data) { return step(model, data, model.integrator()); }

StepFailure advance(const Model& model, Data& data, double t) {
  requireOwnModel(model, data);
  if (!(t >= data.t)) {
    throw std::invalid_argument("findpath: advance to t = " + std::to_string(t) +
                                " s, before the data's t = " + std::to_string(data.t) + " s");
  }
  while (data.t < t) {
    const double next = std::min(nextGridTime(model, data.t), t);
    if (StepFailure f = integrateTo(model, data, next, model.integrator())) return f;
  }
  return {};
}

StepFailure forward(const Model& model, Data& data) {
  requireOwnModel(model, data);
  const Points& x = data.x;
  const Points& v = data.v;
  if (x.rows() != model.objectCount() || v.rows() != model.objectCount()) {
    throw std::invalid_argument("findpath: forward: x and v must have one row per object (" +
                                std::to_string(model.objectCount()) + ")");
  }
  const Evaluation e = data.evaluate(x, v, data.u);
  data.now = e;
  data.settle();
  if (!(x.allFinite() && v.allFinite() && data.u.allFinite()) || !e.inDomain) {
    return diagnoseFailure(model, x, v, data.t, {false, e.saturated});
  }
  return {};
}

void restartCertificate(Data& data) {
  data.stepping.limit = kDivergedGrowth * data.now.liapunov;
}

StepFailure rebind(const Model& model, Data& data) {
  if (model.objectCount() != data.model().objectCount()) {
    throw std::invalid_argument("findpath: rebind: the model has " +
                                std::to_string(model.objectCount()) + " objects, the data " +
                                std::to_string(data.model().objectCount()));
  }
  Data moved(model, data.pool());
  moved.t = data.t;
  moved.x = data.x;
  moved.v = data.v;
  moved.stepping = data.stepping;
  data = std::move(moved);
  StepFailure f = forward(model, data);
  restartCertificate(data);
  return f;
}

Integrator::Integrator(const Model& model, ThreadPool* pool) : model_(model), data_(model, pool) {
  reset(model, data_);
}

Integrator::~Integrator() = default;

StepFailure Integrator::advanceTo(double t1) {
  return integrateTo(model_, data_, t1, model_.integrator(),
                     [this](double t) { return stepped(t); });
}

double Integrator::currentStep() const {
  return model_.integrator() == IntegratorKind::Rk4 ? model_.step() : data_.stepping.h;
}

}  // namespace findpath
