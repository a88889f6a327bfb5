// Whole files or none: written beside the target as NAME.part, then renamed over it.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "findpath/media/png.hpp"  // MediaError

namespace findpath {

// NAME.part beside `file`: where a file is written before it is renamed into place.
inline std::filesystem::path partPath(const std::filesystem::path& file) {
  std::filesystem::path tmp = file;
  tmp += ".part";
  return tmp;
}

// Moves a finished NAME.part over `file`; throws MediaError naming `file`.
inline void commitPart(const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::rename(partPath(file), file, ec);
  if (ec) throw MediaError(file.string() + ": cannot be replaced: " + ec.message());
}

// Writes `text` to `file` through NAME.part; throws MediaError naming `file`.
inline void writeTextAtomic(const std::filesystem::path& file, const std::string& text) {
  {
    std::ofstream out(partPath(file), std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw MediaError(file.string() + ": cannot be written");
  }
  commitPart(file);
}

}  // namespace findpath
