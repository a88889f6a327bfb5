// DIR/index.html: one page, readable offline, with the verdict, the results per object, the
// run in 3D (replay.hpp), the poster, the video and the plots. Images are embedded; the video
// and the replay's files, large, are beside it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "findpath/media/png.hpp"
#include "findpath/media/replay.hpp"

namespace findpath {

// The verdict's colour: green (all well), amber (well, with a warning), red.
enum class PageTone { Good, Warning, Bad };

struct PageContent {
  std::string title;    // e.g. "example1"
  std::string verdict;  // the one-line verdict
  PageTone tone = PageTone::Good;
  std::vector<std::pair<std::string, std::string>> facts;  // label, value
  std::string tableTitle = "Objects";                      // the results table's heading
  std::vector<std::string> header;                         // the results table
  std::vector<std::vector<std::string>> rows;
  std::optional<ReplaySummary> replay;       // DIR/replay/ written: the page shows the run in 3D
  std::filesystem::path poster;              // PNG to embed, or empty
  std::filesystem::path video;               // MP4 beside the page, or empty
  std::vector<std::filesystem::path> plots;  // PNGs to embed
  std::vector<std::string> notes;            // what is missing and why (plots skipped, ...)
};

// Writes the page atomically. Throws MediaError if an image cannot be read.
void writeReportPage(const std::filesystem::path& file, const PageContent& content);

}  // namespace findpath
