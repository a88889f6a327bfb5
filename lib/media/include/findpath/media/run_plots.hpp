// The figures of one run: controls, the Liapunov certificate, clearances, distances to target.
#pragma once

#include <filesystem>
#include <vector>

#include "findpath/core/metrics.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"
#include "findpath/media/plot.hpp"

namespace findpath {

// The four figures of a run (validation may be null: no Bullet contacts to mark):
//   controls   u_i, v_i, w_i against time, one panel per axis, one line per object;
//   liapunov   L(t) on a log axis, and dL/dt (from the samples) beside -sum r^T K r;
//   clearance  point and solid clearance of the pairs that come closest, the zero line, and
//              Bullet's contacts shaded;
//   distance   each object's distance to its target centre, with the target radius.
std::vector<PlotSpec> runPlots(const Model& model, const Trajectory& trajectory,
                               const Report& report, const Validation* validation);

// Writes them into dir (created). Returns the PNG paths.
std::vector<std::filesystem::path> writeRunPlots(const std::filesystem::path& dir,
                                                 const Model& model, const Trajectory& trajectory,
                                                 const Report& report,
                                                 const Validation* validation);

}  // namespace findpath
