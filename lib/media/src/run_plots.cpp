#include "findpath/media/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "findpath/core/format.hpp"
#include "findpath/core/palette.hpp"

namespace findpath {

namespace {

// Pairs drawn in the clearance figure: the ones that come closest.
constexpr int kClosestPairs = 8;
// Bars of the histogram of closest approaches.
constexpr int kBins = 40;

PlotSeries line(const Series& s, const std::string& title, const std::string& colour,
                bool dashed = false) {
  PlotSeries out{title, colour, {}, {}, dashed};
  for (const auto& [t, v] : s.points()) {
    out.x.push_back(t);
    out.y.push_back(v);
  }
  return out;
}

// Shades a contact at least a 250th of the run wide, so that a contact of one substep shows.
void addContacts(PlotPanel& panel, const Validation* val, double duration) {
  if (val == nullptr) return;
  for (const ContactEvent& c : val->contacts) {
    const double mid = 0.5 * (c.tStart + c.tEnd),
                 half = std::max(0.5 * (c.tEnd - c.tStart), duration / 500.0);
    panel.spans.emplace_back(mid - half, mid + half);
  }
}

const char* kGrey[4] = {"#9ecae1", "#4292c6", "#08519c", "#08306b"};

// The legend's room right of the plots (rmargin at 0.78 of 1000 pixels, DejaVu Sans at 10
// points) holds about this many columns: a longer name is shortened around an ellipsis there.
constexpr int kLegendColumns = 28;

std::string legendName(const Model& m, int i) {
  return shortenText(m.objectName(i), kLegendColumns);
}

}  // namespace

std::vector<PlotSpec> runPlots(const Model& m, const Report& rep, const Validation* val) {
  const int n = m.objectCount();
  const RunSeries& s = rep.series;
  const bool few = !s.distance.empty();
  const bool contact = val ? !val->collisionFree() : rep.overlap();
  std::vector<PlotSpec> out;

  PlotSpec controls{"controls", m.name() + ": the controllers against time", "t (s)", {}, 1000,
                    800};
  if (few) {
    const char* axes[3] = {"u_i (x)", "v_i (y)", "w_i (z)"};
    const std::vector<Series>* per[3] = {&s.controlX, &s.controlY, &s.controlZ};
    for (int a = 0; a < 3; ++a) {
      PlotPanel panel(std::string(axes[a]) + " (units/s^2)", false, {{0.0, ""}});
      for (int i = 0; i < n; ++i)
        panel.series.push_back(line((*per[a])[i], legendName(m, i), objectHex(i)));
      controls.panels.push_back(std::move(panel));
    }
  } else {
    controls.title = m.name() + ": |u_i| over the " + std::to_string(n) + " objects";
    controls.height = 600;
    PlotPanel panel("|u_i| (units/s^2)", false);
    for (size_t k = 0; k < s.controlPercentiles.size(); ++k) {
      panel.series.push_back(
          line(s.controlPercentiles[k], s.controlPercentiles[k].name(), kGrey[k]));
    }
    controls.panels.push_back(std::move(panel));
  }
  out.push_back(std::move(controls));

  PlotSpec lia{
      "liapunov", m.name() + ": the Liapunov function and its certificate", "t (s)", {}, 1000, 700};
  PlotPanel lp("L(t)", true);
  lp.series.push_back(line(s.liapunov, "L of eq. (3)", "#333333"));
  PlotPanel dp("dL/dt (1/s)", false, {{0.0, ""}});
  dp.series.push_back(line(s.dLdt, "dL/dt over the steps", "#d62728"));
  dp.series.push_back(line(s.dissipation, "-sum r^T K r (the certificate)", "#1f77b4", true));
  lia.panels = {std::move(lp), std::move(dp)};
  out.push_back(std::move(lia));

  // Clearance: the pairs that come closest, or over many objects the smallest of all.
  std::vector<const RunSeries::Pair*> pairs;
  for (const RunSeries::Pair& p : s.pairs) pairs.push_back(&p);
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const auto* a, const auto* b) { return a->closest < b->closest; });
  const size_t allPairs = pairs.size();
  if (pairs.size() > kClosestPairs) pairs.resize(kClosestPairs);
  std::string what = pairs.empty() ? "the smallest clearance over all pairs"
                     : allPairs > pairs.size()
                         ? "clearance of the " + std::to_string(pairs.size()) +
                               " pairs that come closest (of " + std::to_string(allPairs) + ")"
                         : "clearance of the " + std::to_string(pairs.size()) + " pairs";
  PlotSpec cl{
      "clearance", m.name() + ": " + what + (val && contact ? " (red: Bullet contacts)" : ""),
      "t (s)",     {},
      1000,        750};
  for (bool solid : {false, true}) {
    PlotPanel panel(solid ? "surface to surface" : "centre to surface", false,
                    {{0.0, contact ? "contact" : ""}});
    if (pairs.empty()) {
      panel.series.push_back(
          line(solid ? s.clearanceSolid : s.clearancePoint, "closest pair", "#333333"));
    }
    for (size_t q = 0; q < pairs.size(); ++q) {
      panel.series.push_back(line(solid ? pairs[q]->solid : pairs[q]->point, pairs[q]->name,
                                  objectHex(static_cast<int>(q))));
    }
    addContacts(panel, val, m.duration());
    cl.panels.push_back(std::move(panel));
  }
  out.push_back(std::move(cl));

  PlotSpec dist{"distance", m.name() + ": distance of each object to its target centre",
                "t (s)",    {},
                1000,       600};
  PlotPanel dpanel("|x_i - p_i| (units)", true);
  if (few) {
    for (int i = 0; i < n; ++i)
      dpanel.series.push_back(line(s.distance[i], legendName(m, i), objectHex(i)));
  } else {
    dist.title = m.name() + ": distance to target over the " + std::to_string(n) + " objects";
    for (size_t k = 0; k < s.distancePercentiles.size(); ++k) {
      dpanel.series.push_back(
          line(s.distancePercentiles[k], s.distancePercentiles[k].name(), kGrey[k]));
    }
  }
  std::set<double> radii(m.targetRadius().data(), m.targetRadius().data() + n);
  for (double r : radii) {
    if (radii.size() <= 8) dpanel.hlines.emplace_back(r, radii.size() == 1 ? "target radius" : "");
  }
  dist.panels.push_back(std::move(dpanel));
  out.push_back(std::move(dist));

  if (!few) {
    // How close each object came to anything: the distribution of its closest approach.
    double lo = 1e300, hi = -1e300;
    for (const ObjectResult& o : rep.objects) {
      if (!std::isfinite(o.minClearance)) continue;
      lo = std::min(lo, o.minClearance), hi = std::max(hi, o.minClearance);
    }
    if (lo <= hi) {
      const double width = hi > lo ? (hi - lo) / kBins : 1.0;
      std::vector<double> count(kBins, 0.0);
      for (const ObjectResult& o : rep.objects) {
        if (!std::isfinite(o.minClearance)) continue;
        count[std::min(kBins - 1, static_cast<int>((o.minClearance - lo) / width))] += 1;
      }
      PlotSpec hist{"closest",
                    m.name() + ": each object's closest approach (surface to surface)",
                    "closest approach over the run (units)",
                    {},
                    1000,
                    600};
      PlotPanel panel("objects", false);
      PlotSeries bars{"objects", "#4292c6", {}, {}};
      bars.boxes = true;
      for (int k = 0; k < kBins; ++k) {
        bars.x.push_back(lo + (k + 0.5) * width);
        bars.y.push_back(count[k]);
      }
      panel.series.push_back(std::move(bars));
      panel.vlines.emplace_back(0.0, contact ? "contact" : "");
      hist.panels.push_back(std::move(panel));
      out.push_back(std::move(hist));
    }
  }
  return out;
}

const std::vector<std::string>& runPlotNames() {
  static const std::vector<std::string> names = {"controls", "liapunov", "clearance", "distance",
                                                 "closest"};
  return names;
}

std::vector<std::filesystem::path> writeRunPlots(const std::filesystem::path& dir, const Model& m,
                                                 const Report& rep, const Validation* val) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw MediaError(dir.string() + ": cannot create the plots folder: " + ec.message());
  std::vector<std::filesystem::path> files;
  for (const PlotSpec& spec : runPlots(m, rep, val)) {
    writePlot(dir, spec);
    files.push_back(dir / (spec.name + ".png"));
  }
  return files;
}

}  // namespace findpath
