// The figures of one run, drawn from what the monitor kept of every step (never from thinned
// samples): controls, the Liapunov certificate, clearances, distances to target.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "findpath/core/metrics.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/validation.hpp"
#include "findpath/media/plot.hpp"

namespace findpath {

// The figures of a run (validation may be null: no Bullet contacts to mark):
//   controls   u_i, v_i, w_i against time, one panel per axis, one line per object (many
//              objects: the distribution of |u_i| over them);
//   liapunov   L(t) on a log axis, and dL/dt beside -sum r^T K r;
//   clearance  point and solid clearance of the pairs that come closest (many objects: the
//              smallest over all pairs), the zero line, and Bullet's contacts shaded;
//   distance   each object's distance to its target centre (many: its distribution), with the
//              target radius;
//   closest    many objects only: how close each object came to anything, as a histogram.
std::vector<PlotSpec> runPlots(const Model& model, const Report& report,
                               const Validation* validation);

// Every name runPlots may give a figure (each written as NAME.png, NAME.dat and NAME.gp).
const std::vector<std::string>& runPlotNames();

// Writes them into dir (created). Returns the PNG paths. Throws MediaError (no gnuplot, ...).
std::vector<std::filesystem::path> writeRunPlots(const std::filesystem::path& dir,
                                                 const Model& model, const Report& report,
                                                 const Validation* validation);

}  // namespace findpath
