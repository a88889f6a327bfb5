// The one-line verdict of a run, as the console, the page and the tables say it.
#pragma once

#include <string>

#include "pipeline.hpp"

namespace findpath {

// An RK4 run: how many objects reached their targets, and the closest approach.
std::string rk4Verdict(const RunResult& run);
// A run judged by Bullet: collision-free or the first contact, and any failure or loose bound.
std::string judgedVerdict(const RunResult& run);
// The verdict the run's engine gives, and whether it is good news.
std::string verdictOf(const RunResult& run);
bool goodRun(const RunResult& run);

}  // namespace findpath
