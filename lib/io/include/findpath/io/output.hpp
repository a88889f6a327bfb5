// Output files, whole or absent: every file findpath writes goes through here. It is written
// beside its name as NAME.part and renamed over NAME when complete, so that a reader (or a run
// that was killed) never leaves half a file under the real name.
#pragma once

#include <filesystem>
#include <string>

#include "findpath/io/errors.hpp"

namespace findpath {

// Creates the folder (and its parents) or throws OutputError.
void prepareOutputDir(const std::filesystem::path& dir);

// A file being written: write to temp(), by any means (a stream, libpng, a child process), then
// commit() renames it over the final name. Destroyed uncommitted, it removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path file);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& path() const { return file_; }
  const std::filesystem::path& temp() const { return temp_; }
  // Renames the temporary over the file; throws OutputError naming the file.
  void commit();
  // Removes the temporary now (as the destructor would).
  void discard();

 private:
  std::filesystem::path file_, temp_;
  bool open_ = true;
};

// Writes `content` through an AtomicFile. Throws OutputError naming the file.
void writeFileAtomic(const std::filesystem::path& file, const std::string& content);

}  // namespace findpath
