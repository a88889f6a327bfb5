#include "findpath/io/trajectory_reader.hpp"

#include <charconv>
#include <cstring>
#include <string>

#include "findpath/io/errors.hpp"

namespace findpath {

namespace {

// The data offset of a float64 .npy file written by TrajectoryFile, and its shape's first number.
std::streamoff npyStart(std::ifstream& in, const std::filesystem::path& file, long long& first) {
  char magic[10];
  if (!in.read(magic, 10) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    throw OutputError(file.string() + ": not a .npy file");
  const int len = static_cast<unsigned char>(magic[8]) | static_cast<unsigned char>(magic[9]) << 8;
  std::string dict(len, '\0');
  if (!in.read(dict.data(), len) || dict.find("'descr': '<f8'") == std::string::npos ||
      dict.find("'fortran_order': False") == std::string::npos)
    throw OutputError(file.string() + ": expected little-endian float64 in C order");
  const size_t at = dict.find("'shape': (");
  if (at == std::string::npos) throw OutputError(file.string() + ": no shape in its header");
  const char* p = dict.data() + at + 10;
  if (std::from_chars(p, dict.data() + dict.size(), first).ec != std::errc())
    throw OutputError(file.string() + ": its shape cannot be read");
  return 10 + len;
}

// The field after a CSV cell that starts at p (a quoted one may hold commas and "").
const char* skipCell(const char* p, const char* end) {
  if (p < end && *p == '"') {
    for (++p; p < end; ++p) {
      if (*p == '"' && (p + 1 >= end || p[1] != '"')) break;
      if (*p == '"') ++p;
    }
  }
  while (p < end && *p != ',') ++p;
  return p < end ? p + 1 : p;
}

}  // namespace

TrajectoryReader::TrajectoryReader(const std::filesystem::path& dir, int objects) : n_(objects) {
  std::error_code ec;
  npy_ = std::filesystem::is_regular_file(dir / "trajectory.npy", ec);
  file_ = dir / (npy_ ? "trajectory.npy" : "trajectory.csv");
  in_.open(file_, std::ios::binary);
  if (!in_) throw OutputError(file_.string() + ": cannot be read (no trajectory was written)");
  if (npy_) {
    long long samples = 0;
    data_ = npyStart(in_, file_, samples);
    std::ifstream times(dir / "time.npy", std::ios::binary);
    long long count = 0;
    if (!times) throw OutputError((dir / "time.npy").string() + ": cannot be read");
    npyStart(times, dir / "time.npy", count);
    if (count != samples)
      throw OutputError((dir / "time.npy").string() + ": holds " + std::to_string(count) +
                        " times for " + std::to_string(samples) + " samples");
    time_.resize(samples);
    if (!times.read(reinterpret_cast<char*>(time_.data()),
                    static_cast<std::streamsize>(samples * sizeof(double))))
      throw OutputError((dir / "time.npy").string() + ": shorter than its header says");
    return;
  }
  // CSV: where each sample's rows start (n rows a sample), and its time.
  std::string line;
  if (!std::getline(in_, line) || line != "t,object,x,y,z,vx,vy,vz,ux,uy,uz")
    throw OutputError(file_.string() + ": not findpath's trajectory (its header differs)");
  long long row = 0;
  for (std::streamoff at = in_.tellg(); std::getline(in_, line); at = in_.tellg(), ++row) {
    if (row % n_ != 0) continue;
    double t = 0.0;
    if (std::from_chars(line.data(), line.data() + line.size(), t).ec != std::errc())
      throw OutputError(file_.string() + ": row " + std::to_string(row + 2) + ": no time");
    rows_.push_back(at);
    time_.push_back(t);
  }
  if (row % n_ != 0)
    throw OutputError(file_.string() + ": " + std::to_string(row) +
                      " rows are not whole samples of " + std::to_string(n_) + " objects");
  in_.clear();
}

void TrajectoryReader::read(int s, Points& x, Points& v, Points& u) {
  x.resize(n_, 3);
  v.resize(n_, 3);
  u.resize(n_, 3);
  if (npy_) {
    buffer_.resize(static_cast<size_t>(n_) * 9);
    in_.seekg(data_ + static_cast<std::streamoff>(s) * n_ * 9 * 8);
    if (!in_.read(reinterpret_cast<char*>(buffer_.data()),
                  static_cast<std::streamsize>(buffer_.size() * sizeof(double))))
      throw OutputError(file_.string() + ": sample " + std::to_string(s) + " cannot be read");
    for (int i = 0; i < n_; ++i) {
      for (int a = 0; a < 3; ++a) {
        x(i, a) = buffer_[9 * i + a];
        v(i, a) = buffer_[9 * i + 3 + a];
        u(i, a) = buffer_[9 * i + 6 + a];
      }
    }
    return;
  }
  in_.seekg(rows_[s]);
  std::string line;
  for (int i = 0; i < n_; ++i) {
    if (!std::getline(in_, line))
      throw OutputError(file_.string() + ": sample " + std::to_string(s) + " is cut short");
    const char* end = line.data() + line.size();
    const char* p = skipCell(skipCell(line.data(), end), end);
    for (int a = 0; a < 9; ++a) {
      double value = 0.0;
      const auto r = std::from_chars(p, end, value);
      if (r.ec != std::errc())
        throw OutputError(file_.string() + ": sample " + std::to_string(s) + ", object " +
                          std::to_string(i) + ": a number cannot be read");
      (a < 3 ? x(i, a) : a < 6 ? v(i, a - 3) : u(i, a - 6)) = value;
      p = r.ptr < end ? r.ptr + 1 : r.ptr;
    }
  }
}

}  // namespace findpath
