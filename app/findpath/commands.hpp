// The commands of findpath, one file each; main dispatches to the one that was parsed.
#pragma once

#include "cli.hpp"

namespace findpath {

Command addSimulate(CLI::App& app);
Command addValidate(CLI::App& app);
Command addRender(CLI::App& app);
Command addSweep(CLI::App& app);
Command addGenerate(CLI::App& app);
Command addTune(CLI::App& app);
Command addMerge(CLI::App& app);
#ifdef FINDPATH_WITH_VIEWER
Command addView(CLI::App& app);
#endif

}  // namespace findpath
