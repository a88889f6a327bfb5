#include "findpath/media/plot.hpp"

#include "findpath/io/output.hpp"
#include "process.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace findpath {

namespace {

std::string gpString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void number(std::string& out, double v) {
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

}  // namespace

void writePlot(const std::filesystem::path& dir, const PlotSpec& spec) {
  // Data: one gnuplot index (block) per series, panels one after another.
  std::string data;
  int block = 0;
  std::ostringstream gp;
  gp << "# " << spec.title << "\n# Made by findpath; edit and run: gnuplot " << spec.name << ".gp\n"
     << "set terminal pngcairo size " << spec.width << "," << spec.height
     << " enhanced font 'DejaVu Sans,10' linewidth 1.5\n"
     << "set output " << gpString(spec.name + ".png") << "\n"
     << "set grid lc rgb '#dddddd'\nset key outside right top box opaque\nset border lc rgb "
        "'#444444'\n"
     // Fixed margins line the stacked panels up whatever their legends' widths.
     << "set lmargin at screen 0.08\nset rmargin at screen 0.78\n";
  const int n = static_cast<int>(spec.panels.size());
  if (n > 1) {
    gp << "set multiplot layout " << n << ",1 title " << gpString(spec.title) << " font ',12'\n";
  } else {
    gp << "set title " << gpString(spec.title) << " font ',12'\n";
  }
  for (int p = 0; p < n; ++p) {
    const PlotPanel& panel = spec.panels[p];
    gp << "unset object\nset ylabel " << gpString(panel.ylabel) << "\n"
       << (p == n - 1 ? "set xlabel " + gpString(spec.xlabel) : std::string("unset xlabel")) << "\n"
       << (panel.logY ? "set logscale y\nset format y '10^{%L}'\n"
                      : "unset logscale y\nset format y '% g'\n");
    int rect = 1;
    for (const auto& [a, b] : panel.spans) {
      gp << "set object " << rect++ << " rect from " << a << ", graph 0 to " << b
         << ", graph 1 fc rgb '#e41a1c' fs transparent solid 0.25 noborder behind\n";
    }
    gp << "unset arrow\nunset label\n";
    for (const auto& [x, label] : panel.vlines) {
      gp << "set arrow from " << x << ", graph 0 to " << x
         << ", graph 1 nohead lw 1.2 dt 3 lc rgb '#e41a1c'\n";
      if (!label.empty())
        gp << "set label " << gpString(label) << " at " << x << ", graph 0.95 offset 0.5,0\n";
    }
    std::vector<std::string> parts;
    for (const PlotSeries& s : panel.series) {
      for (size_t k = 0; k < s.x.size(); ++k) {
        number(data, s.x[k]);
        data += ' ';
        number(data, s.y[k]);
        data += '\n';
      }
      data += "\n\n";
      std::ostringstream part;
      part << gpString(spec.name + ".dat") << " index " << block++ << " using 1:2 with "
           << (s.boxes     ? "boxes fs solid 0.6 noborder"
               : s.scatter ? "points pt 7 ps 0.8"
               : s.points  ? "linespoints pt 7 ps 0.8 lw 1.6"
                           : "lines lw 1.6")
           << (s.dashed ? " dt 2" : "");
      if (!s.colour.empty()) part << " lc rgb " << gpString(s.colour);
      part << " title " << gpString(s.title) << " noenhanced";
      parts.push_back(part.str());
    }
    for (const auto& [y, title] : panel.hlines) {
      std::ostringstream part;
      part << y << " with lines lw 1.2 dt 3 lc rgb '#555555' "
           << (title.empty() ? "notitle" : "title " + gpString(title));
      parts.push_back(part.str());
    }
    gp << "plot ";
    for (size_t k = 0; k < parts.size(); ++k) gp << (k ? ", \\\n     " : "") << parts[k];
    gp << "\n";
  }
  if (n > 1) gp << "unset multiplot\n";

  // Every file whole or not at all: gnuplot draws into NAME.png.part from a script that says so,
  // and the script kept beside the plot (which writes NAME.png) goes in last.
  writeFileAtomic(dir / (spec.name + ".dat"), data);
  const std::string script = gp.str();
  const std::string output = "set output " + gpString(spec.name + ".png") + "\n";
  AtomicFile png(dir / (spec.name + ".png"));
  std::string drawing = script;
  drawing.replace(drawing.find(output), output.size(),
                  "set output " + gpString(png.temp().filename().string()) + "\n");
  AtomicFile drawingScript(dir / (spec.name + ".draw.gp"));
  {
    std::ofstream tmp(drawingScript.temp(), std::ios::binary);
    tmp << drawing;
    if (!tmp.flush()) throw OutputError(drawingScript.temp().string() + ": cannot be written");
  }
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot '" +
                          drawingScript.temp().filename().string() + "' 2>&1";
  int status = 0;
  const std::string out = captureCommand(cmd, status);
  drawingScript.discard();
  if (status < 0) throw MediaError("plots: cannot start gnuplot");
  if (status != 0) {
    throw MediaError((dir / (spec.name + ".gp")).string() + ": gnuplot failed" +
                     (out.find("not found") != std::string::npos
                          ? " (is gnuplot installed? apt-get install gnuplot-nox)"
                          : ": " + out));
  }
  png.commit();
  writeFileAtomic(dir / (spec.name + ".gp"), script);
}

}  // namespace findpath
