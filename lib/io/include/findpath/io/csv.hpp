// CSV as RFC 4180 writes it: every file findpath writes and reads (trajectory.csv, sweep.csv,
// tune.csv) quotes a cell that holds a comma, a quote or a line break, so that any name a
// scenario gives its objects stays one cell.
#pragma once

#include <string>
#include <vector>

namespace findpath {

// The cell as it goes into a line: itself, or in double quotes with each quote doubled.
std::string csvField(const std::string& cell);

// The cells of one line (without its line break), quotes removed.
std::vector<std::string> csvCells(const std::string& line);

}  // namespace findpath
