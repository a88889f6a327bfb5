#include "findpath/io/output.hpp"

#include <unistd.h>

#include <fstream>

namespace findpath {

void prepareOutputDir(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw OutputError(dir.string() + ": is a file, expected an output folder");
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create the output folder: " + ec.message());
  if (access(dir.c_str(), W_OK) != 0) {
    throw OutputError(dir.string() + ": the output folder is not writable");
  }
}

AtomicFile::AtomicFile(std::filesystem::path file) : file_(std::move(file)), temp_(file_) {
  temp_ += ".part";
}

AtomicFile::~AtomicFile() {
  discard();
}

void AtomicFile::discard() {
  if (!open_) return;
  open_ = false;
  std::error_code ignored;
  std::filesystem::remove(temp_, ignored);
}

void AtomicFile::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, file_, ec);
  if (ec) {
    discard();
    throw OutputError(file_.string() + ": cannot be replaced: " + ec.message());
  }
  open_ = false;
}

void writeFileAtomic(const std::filesystem::path& file, const std::string& content) {
  AtomicFile out(file);
  {
    std::ofstream stream(out.temp(), std::ios::binary | std::ios::trunc);
    if (!stream) throw OutputError(file.string() + ": cannot be written");
    stream.write(content.data(), static_cast<std::streamsize>(content.size()));
    stream.flush();
    if (!stream) throw OutputError(file.string() + ": writing failed (disk full?)");
  }
  out.commit();
}

}  // namespace findpath
