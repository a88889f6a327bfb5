#include "findpath/media/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "findpath/core/palette.hpp"

namespace findpath {

namespace {

// Points per line: finer than the figure's pixels.
constexpr int kPlotPoints = 2000;
// Pairs drawn in the clearance figure: the ones that come closest.
constexpr int kClosestPairs = 8;

int strideOf(const Trajectory& tr) {
  return std::max(1, tr.samples() / kPlotPoints);
}

// Sample indices to plot: every stride-th and the last.
std::vector<int> picks(const Trajectory& tr) {
  std::vector<int> s;
  for (int k = 0; k < tr.samples(); k += strideOf(tr)) s.push_back(k);
  if (!s.empty() && s.back() != tr.samples() - 1) s.push_back(tr.samples() - 1);
  return s;
}

struct Pair {
  int i, k;  // object i and object k (moving) or fixed antitarget k
  bool moving;
  double closest;  // smallest solid clearance over the run
  std::string name;
};

}  // namespace

std::vector<PlotSpec> runPlots(const Model& m, const Trajectory& tr, const Report& rep,
                               const Validation* val) {
  const int n = m.objectCount();
  const std::vector<int> at = picks(tr);
  std::vector<PlotSpec> out;

  PlotSpec controls{"controls", m.name() + ": the controllers against time", "t (s)", {}, 1000,
                    800};
  const char* axes[3] = {"u_i (x)", "v_i (y)", "w_i (z)"};
  for (int a = 0; a < 3; ++a) {
    PlotPanel panel{std::string(axes[a]) + " (units/s^2)", false, {}, {{0.0, ""}}, {}};
    for (int i = 0; i < n; ++i) {
      PlotSeries s{m.objectName(i), objectHex(i), {}, {}};
      for (int k : at) {
        s.x.push_back(tr.time[k]);
        s.y.push_back(tr.control(k)(i, a));
      }
      panel.series.push_back(std::move(s));
    }
    controls.panels.push_back(std::move(panel));
  }
  out.push_back(std::move(controls));

  PlotSpec lia{
      "liapunov", m.name() + ": the Liapunov function and its certificate", "t (s)", {}, 1000, 700};
  PlotPanel lp{"L(t)", true, {}, {}, {}};
  PlotSeries ls{"L of eq. (3)", "#333333", {}, {}};
  for (int k : at) {
    ls.x.push_back(tr.time[k]);
    ls.y.push_back(std::max(rep.liapunovSamples[k], std::numeric_limits<double>::min()));
  }
  lp.series.push_back(std::move(ls));
  PlotPanel dp{"dL/dt (1/s)", false, {}, {{0.0, ""}}, {}};
  PlotSeries est{"dL/dt from the samples", "#d62728", {}, {}};
  PlotSeries cert{"-sum r^T K r (the certificate)", "#1f77b4", {}, {}, true};
  for (int k : at) {
    if (k == 0 || k + 1 >= tr.samples()) continue;
    const double dldt = (rep.liapunovSamples[k + 1] - rep.liapunovSamples[k - 1]) /
                        (tr.time[k + 1] - tr.time[k - 1]);
    est.x.push_back(tr.time[k]);
    est.y.push_back(dldt);
    cert.x.push_back(tr.time[k]);
    cert.y.push_back(-(tr.velocity(k).array().square() * m.convergence().array()).sum());
  }
  dp.series.push_back(std::move(est));
  dp.series.push_back(std::move(cert));
  lia.panels = {std::move(lp), std::move(dp)};
  out.push_back(std::move(lia));

  // Clearance: every pair's closest approach first, to keep the figure to the pairs that matter.
  std::vector<Pair> pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j)
      pairs.push_back({i, j, true, 0, m.objectName(i) + "-" + m.objectName(j)});
    for (int k = 0; k < m.fixedCount(); ++k) {
      if (k != i) pairs.push_back({i, k, false, 0, m.objectName(i) + "-" + m.fixedName(k)});
    }
  }
  auto clearance = [&](const Pair& p, int s, bool solid) {
    const auto x = tr.position(s);
    const double ri = m.objectRadius()(p.i);
    if (p.moving) {
      const double d = (x.row(p.i) - x.row(p.k)).norm(), rj = m.objectRadius()(p.k);
      return solid ? d - ri - rj : d - std::max(ri, rj);
    }
    const double d = (x.row(p.i) - m.fixedCenter().row(p.k)).norm() - m.fixedRadius()(p.k);
    return solid ? d - ri : d;
  };
  for (Pair& p : pairs) {
    p.closest = std::numeric_limits<double>::infinity();
    for (int s : at) p.closest = std::min(p.closest, clearance(p, s, true));
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.closest < b.closest; });
  if (pairs.size() > kClosestPairs) pairs.resize(kClosestPairs);
  PlotSpec cl{"clearance",
              m.name() + ": clearance of the " + std::to_string(pairs.size()) +
                  " pairs that come closest" +
                  (val && !val->contacts.empty() ? " (red: Bullet contacts)" : ""),
              "t (s)",
              {},
              1000,
              750};
  for (bool solid : {false, true}) {
    PlotPanel panel{
        solid ? "surface to surface" : "centre to surface", false, {}, {{0.0, "contact"}}, {}};
    for (size_t q = 0; q < pairs.size(); ++q) {
      PlotSeries s{pairs[q].name, objectHex(static_cast<int>(q)), {}, {}};
      for (int k : at) {
        s.x.push_back(tr.time[k]);
        s.y.push_back(clearance(pairs[q], k, solid));
      }
      panel.series.push_back(std::move(s));
    }
    if (val) {
      for (const ContactEvent& c : val->contacts)
        panel.spans.emplace_back(c.tStart, std::max(c.tEnd, c.tStart + 1e-3));
    }
    cl.panels.push_back(std::move(panel));
  }
  out.push_back(std::move(cl));

  PlotSpec dist{"distance", m.name() + ": distance of each object to its target centre",
                "t (s)",    {},
                1000,       600};
  PlotPanel dpanel{"|x_i - p_i| (units)", true, {}, {}, {}};
  std::set<double> radii;
  for (int i = 0; i < n; ++i) {
    PlotSeries s{m.objectName(i), objectHex(i), {}, {}};
    for (int k : at) {
      s.x.push_back(tr.time[k]);
      s.y.push_back(std::max(1e-9, (tr.position(k).row(i) - m.targetCenter().row(i)).norm()));
    }
    dpanel.series.push_back(std::move(s));
    radii.insert(m.targetRadius()(i));
  }
  for (double r : radii) dpanel.hlines.emplace_back(r, radii.size() == 1 ? "target radius" : "");
  dist.panels.push_back(std::move(dpanel));
  out.push_back(std::move(dist));
  return out;
}

std::vector<std::filesystem::path> writeRunPlots(const std::filesystem::path& dir, const Model& m,
                                                 const Trajectory& tr, const Report& rep,
                                                 const Validation* val) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw MediaError(dir.string() + ": cannot create the plots folder: " + ec.message());
  std::vector<std::filesystem::path> files;
  for (const PlotSpec& spec : runPlots(m, tr, rep, val)) {
    writePlot(dir, spec);
    files.push_back(dir / (spec.name + ".png"));
  }
  return files;
}

}  // namespace findpath
