// Figures through gnuplot (pngcairo): each figure's data and script stay beside its PNG, so a
// user can restyle it and run `gnuplot NAME.gp` again.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "findpath/media/png.hpp"

namespace findpath {

struct PlotSeries {
  std::string title;
  std::string colour;  // "#rrggbb"; empty: gnuplot's
  std::vector<double> x, y;
  bool dashed = false;
  bool points = false;  // points instead of a line
  bool boxes = false;   // bars (a histogram) instead of a line
  bool scatter = false;  // points alone, unjoined
};

struct PlotPanel {
  explicit PlotPanel(std::string y, bool log = false,
                     std::vector<std::pair<double, std::string>> lines = {})
      : ylabel(std::move(y)), logY(log), hlines(std::move(lines)) {}
  std::string ylabel;
  bool logY = false;
  std::vector<PlotSeries> series;
  std::vector<std::pair<double, std::string>> hlines;  // y and its legend title ("" for none)
  std::vector<std::pair<double, std::string>> vlines;  // x and its label ("" for none)
  std::vector<std::pair<double, double>> spans;        // x intervals shaded red (contacts)
};

struct PlotSpec {
  std::string name;  // file stem: NAME.png, NAME.dat, NAME.gp
  std::string title;
  std::string xlabel;
  std::vector<PlotPanel> panels;  // stacked top to bottom, sharing x
  int width = 1000, height = 600;
};

// Writes NAME.dat and NAME.gp into dir and runs gnuplot there. Throws MediaError (no gnuplot,
// gnuplot failed: its message included).
void writePlot(const std::filesystem::path& dir, const PlotSpec& spec);

}  // namespace findpath
