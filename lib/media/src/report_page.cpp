#include "findpath/media/report_page.hpp"

#include "base64.hpp"
#include "findpath/io/output.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace findpath {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string embedPng(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MediaError(file.string() + ": cannot be read for the report page");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return "data:image/png;base64," + base64(bytes.str());
}

// Marks, on the page itself, any image or video that did not load (and tells a test through
// data-media on <body>).
const char* kCheckScript = R"(<script>
window.addEventListener('load', function () {
  var imgs = Array.from(document.images), bad = imgs.filter(function (i) { return !i.naturalWidth; });
  bad.forEach(function (i) { i.insertAdjacentHTML('afterend', '<p class="missing">image missing</p>'); });
  var v = document.querySelector('video'), done = function (state) {
    document.body.dataset.media = 'images ' + (imgs.length - bad.length) + '/' + imgs.length + '; video ' + state;
  };
  var failed = function () {
    v.insertAdjacentHTML('afterend', '<p class="missing">video missing or unplayable</p>'); done('error');
  };
  if (!v) { done('none'); return; }
  if (v.readyState >= 1) { done('ok'); return; }
  if (v.error || v.networkState === 3) { failed(); return; }
  v.addEventListener('loadedmetadata', function () { done('ok'); });
  v.addEventListener('error', failed);
});
</script>)";

std::string megabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MB", bytes / 1e6);
  return buf;
}

// The run in 3D: the replay's script draws into #replay from the files beside the page.
void writeReplaySection(std::ostringstream& h, const ReplaySummary& r) {
  char quantum[32];
  std::snprintf(quantum, sizeof quantum, "%.3g", r.quantum);
  h << "<h2>The run in 3D</h2>\n<p>Drag to turn, right-drag (or shift-drag) to pan, scroll to "
       "zoom; click an object, or its row, to pick it. "
    << r.samples << " samples" << (r.subsample.empty() ? "" : " (" + escape(r.subsample) + ")")
    << "; positions quantized to steps of " << quantum
    << " scene units (16 bits over the box the objects moved in); the replay's files, in "
       "replay/ beside this page, take "
    << megabytes(r.bytes) << ".</p>\n<div id=\"replay\"></div>\n";
  for (const char* script : {"three.min.js", "OrbitControls.js", "data.js", "replay.js"})
    h << "<script src=\"replay/" << script << "\"></script>\n";
}

}  // namespace

void writeReportPage(const std::filesystem::path& file, const PageContent& c) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>findpath: "
    << escape(c.title) << "</title>\n<style>\n"
    << "body{font-family:'DejaVu Sans',sans-serif;margin:2em auto;max-width:1100px;color:#222}\n"
    << ".verdict{padding:.6em 1em;border-radius:6px;font-size:1.2em}\n"
    << ".good{background:#e5f5e0;border:1px solid #74c476}.bad{background:#fee0d2;border:1px solid "
       "#fb6a4a}.warning{background:#fff3cd;border:1px solid #f0ad4e}\n"
    << "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.3em "
       ".7em;text-align:right}\n"
    << "th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}\n"
    << "img,video{max-width:100%;border:1px solid #ddd;margin:.5em 0}.missing{color:#c00}\n"
    << "dl{display:grid;grid-template-columns:max-content auto;gap:.2em 1em}dt{color:#666}\n"
    << "#replay canvas{border:1px solid #ddd;display:block;margin:.5em 0;touch-action:none}\n"
    << ".replay-bar button{margin-right:.2em}.replay-selected{background:#fde0dd}\n"
    << "#replay-table td{cursor:pointer}\n"
    << "</style></head>\n<body>\n<h1>findpath: " << escape(c.title) << "</h1>\n"
    << "<p class=\"verdict "
    << (c.tone == PageTone::Good      ? "good"
        : c.tone == PageTone::Warning ? "warning"
                                      : "bad")
    << "\">" << escape(c.verdict) << "</p>\n";
  for (const std::string& note : c.notes) h << "<p class=\"missing\">" << escape(note) << "</p>\n";
  h << "<dl>\n";
  for (const auto& [k, v] : c.facts)
    h << "<dt>" << escape(k) << "</dt><dd>" << escape(v) << "</dd>\n";
  h << "</dl>\n<h2>" << escape(c.tableTitle) << "</h2>\n<table><tr>";
  for (const std::string& col : c.header) h << "<th>" << escape(col) << "</th>";
  h << "</tr>\n";
  for (const auto& row : c.rows) {
    h << "<tr>";
    for (const std::string& cell : row) h << "<td>" << escape(cell) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (c.replay) writeReplaySection(h, *c.replay);
  if (!c.poster.empty())
    h << "<h2>The paths</h2>\n<img alt=\"poster\" src=\"" << embedPng(c.poster) << "\">\n";
  if (!c.video.empty()) {
    h << "<h2>Video</h2>\n<video controls preload=\"metadata\" src=\""
      << escape(c.video.filename().string()) << "\"></video>\n";
  }
  if (!c.plots.empty()) h << "<h2>Plots</h2>\n";
  for (const auto& p : c.plots) {
    h << "<figure><img alt=\"" << escape(p.stem().string()) << "\" src=\"" << embedPng(p)
      << "\"><figcaption>" << escape(p.filename().string())
      << " (data and gnuplot script beside it in plots/)"
      << "</figcaption></figure>\n";
  }
  h << kCheckScript << "\n</body></html>\n";
  writeFileAtomic(file, h.str());
}

}  // namespace findpath
