#include "findpath/io/trajectory_file.hpp"

#include "findpath/io/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>

#if defined(__linux__)
#include <fcntl.h>
#endif

namespace findpath {

namespace {

// The .npy header (format 1.0) for float64 data of this shape, padded to a fixed 128 bytes so
// that the number of samples can be written in place when the run ends.
std::string npyHeader(const std::string& shape) {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + shape + "), }";
  const size_t total = 128;
  dict.append(total - 10 - dict.size() - 1, ' ');
  dict += '\n';
  std::string h = "\x93NUMPY";
  h += '\x01';
  h += '\x00';
  const auto len = static_cast<std::uint16_t>(dict.size());
  h += static_cast<char>(len & 0xff);
  h += static_cast<char>(len >> 8);
  return h + dict;
}

void appendNumber(std::string& out, double v) {
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// Chunks sent and not yet written, at most: a few samples of a large run (720 KB each at 10,000
// objects), many of a small one.
constexpr size_t kQueued = 8;
// CSV rows gathered into one chunk up to about this size.
constexpr size_t kChunkBytes = 1 << 20;

}  // namespace

const char* toString(TrajectoryFormat f) {
  return f == TrajectoryFormat::Csv ? "csv" : f == TrajectoryFormat::Npy ? "npy" : "none";
}

std::string trajectoryFiles(TrajectoryFormat f) {
  return f == TrajectoryFormat::Csv   ? "trajectory.csv"
         : f == TrajectoryFormat::Npy ? "trajectory.npy and time.npy"
                                      : "";
}

double trajectoryFileBytes(TrajectoryFormat f, const Model& m, double samples) {
  const double n = m.objectCount();
  if (f == TrajectoryFormat::Csv) return samples * n * 150.0;
  if (f == TrajectoryFormat::Npy) return 256.0 + samples * (n * 72.0 + 8.0);
  return 0.0;
}

TrajectoryFile::TrajectoryFile(const std::filesystem::path& dir, TrajectoryFormat format,
                               const Model& model, int sampleEvery)
    : format_(format), model_(model), every_(std::max(1, sampleEvery)) {
  if (format_ == TrajectoryFormat::None) return;
  const bool csv = format_ == TrajectoryFormat::Csv;
  main_ = std::make_unique<AtomicFile>(dir / (csv ? "trajectory.csv" : "trajectory.npy"));
  out_ = std::fopen(main_->temp().c_str(), "wb");
  if (!out_) throw OutputError(main_->path().string() + ": cannot be written");
  const std::string head = csv ? std::string("t,object,x,y,z,vx,vy,vz,ux,uy,uz\n")
                               : npyHeader("0, " + std::to_string(model.objectCount()) + ", 9");
  if (std::fwrite(head.data(), 1, head.size(), out_) != head.size()) {
    throw OutputError(main_->path().string() + ": writing failed (disk full?)");
  }
  written_ = started_ = dropped_ = static_cast<long long>(head.size());
  if (csv) {
    for (int i = 0; i < model.objectCount(); ++i) names_.push_back(csvField(model.objectName(i)));
  } else {
    time_ = std::make_unique<AtomicFile>(dir / "time.npy");
    times_ = std::fopen(time_->temp().c_str(), "wb");
    if (!times_) throw OutputError(time_->path().string() + ": cannot be written");
    const std::string h = npyHeader("0,");
    if (std::fwrite(h.data(), 1, h.size(), times_) != h.size()) {
      throw OutputError(time_->path().string() + ": writing failed (disk full?)");
    }
  }
  writer_ = std::thread([this] { writerLoop(); });
}

TrajectoryFile::~TrajectoryFile() {
  if (writer_.joinable()) {
    {
      std::lock_guard lock(m_);
      closing_ = true;
    }
    ready_.notify_all();
    writer_.join();
  }
  if (out_) std::fclose(out_);
  if (times_) std::fclose(times_);
}

void TrajectoryFile::writerLoop() {
  std::unique_lock lock(m_);
  for (;;) {
    ready_.wait(lock, [&] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) return;  // closing, and everything sent is written
    Chunk c = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    std::string error;
    if (std::fwrite(c.bytes.data(), 1, c.bytes.size(), out_) != c.bytes.size()) {
      error = main_->path().string() + ": writing failed (disk full?)";
    } else if (c.time && std::fwrite(&c.t, sizeof c.t, 1, times_) != 1) {
      error = time_->path().string() + ": writing failed (disk full?)";
    } else {
      written_ += static_cast<long long>(c.bytes.size());
      error = stream();
    }
    lock.lock();
    busy_ = false;
    if (!error.empty() && failure_.empty()) failure_ = error;
    if (spare_.size() < kQueued) spare_.push_back(std::move(c));
    room_.notify_all();
  }
}

// A trajectory of gigabytes, left to the page cache, is written back when the cache is full of
// it: during the next run, which then waits for the disk (a 10,000-object swap writing 4.3 GB
// took 19 s alone, up to 31 s right after another). Every kStreamWindow bytes are started on
// their way to the disk as they are written, and the window before them, on the disk by then,
// is dropped from the cache: at most two windows are dirty at any time. Hints only: where the
// file system does not take them, nothing changes but the cache.
std::string TrajectoryFile::stream() {
#if defined(__linux__)
  constexpr long long kStreamWindow = 32LL << 20;
  if (!streaming_ || written_ - started_ < kStreamWindow) return {};
  if (std::fflush(out_) != 0) return main_->path().string() + ": writing failed (disk full?)";
  const int fd = fileno(out_);
  // Where the file system does not take the hint, streaming stops; any other error is the
  // writing's (the waits report what the disk refused: EIO, ENOSPC, EDQUOT, ...).
  auto refused = [&]() -> std::string {
    if (errno == EINVAL || errno == ESPIPE || errno == ENOSYS || errno == EOPNOTSUPP) {
      streaming_ = false;
      return {};
    }
    return main_->path().string() + ": writing failed (" + std::strerror(errno) + ")";
  };
  if (::sync_file_range(fd, started_, written_ - started_, SYNC_FILE_RANGE_WRITE) != 0)
    return refused();
  if (started_ > dropped_) {
    const unsigned flags =
        SYNC_FILE_RANGE_WAIT_BEFORE | SYNC_FILE_RANGE_WRITE | SYNC_FILE_RANGE_WAIT_AFTER;
    if (::sync_file_range(fd, dropped_, started_ - dropped_, flags) != 0) return refused();
    ::posix_fadvise(fd, dropped_, started_ - dropped_, POSIX_FADV_DONTNEED);
    dropped_ = started_;
  }
  started_ = written_;
#endif
  return {};
}

void TrajectoryFile::rethrow() {
  if (!failure_.empty()) throw OutputError(failure_);
}

TrajectoryFile::Chunk TrajectoryFile::freeChunk() {
  std::lock_guard lock(m_);
  if (spare_.empty()) return {};
  Chunk c = std::move(spare_.back());
  spare_.pop_back();
  return c;
}

void TrajectoryFile::send(Chunk chunk) {
  {
    std::unique_lock lock(m_);
    room_.wait(lock, [&] { return queue_.size() < kQueued || !failure_.empty(); });
    rethrow();
    queue_.push_back(std::move(chunk));
  }
  ready_.notify_one();
}

void TrajectoryFile::drain() {
  std::unique_lock lock(m_);
  room_.wait(lock, [&] { return (queue_.empty() && !busy_) || !failure_.empty(); });
  rethrow();
}

void TrajectoryFile::write(double t, const Points& x, const Points& v, const Points& u) {
  const int n = model_.objectCount();
  ++samples_;
  if (format_ == TrajectoryFormat::Csv) {
    // Rows gather in the chunk under way until it holds about kChunkBytes.
    if (csvChunk_.bytes.empty()) csvChunk_ = freeChunk(), csvChunk_.bytes.clear();
    std::string& rows = csvChunk_.bytes;
    for (int i = 0; i < n; ++i) {
      appendNumber(rows, t);
      rows += ',';
      rows += names_[i];
      for (const Points* p : {&x, &v, &u}) {
        for (int a = 0; a < 3; ++a) {
          rows += ',';
          appendNumber(rows, (*p)(i, a));
        }
      }
      rows += '\n';
    }
    if (rows.size() >= kChunkBytes) send(std::move(csvChunk_)), csvChunk_ = {};
    return;
  }
  // One sample: n rows of x, y, z, vx, vy, vz, ux, uy, uz (C order).
  Chunk c = freeChunk();
  c.bytes.resize(static_cast<size_t>(n) * 9 * sizeof(double));
  c.t = t;
  c.time = true;
  auto* d = reinterpret_cast<double*>(c.bytes.data());
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      d[9 * i + a] = x(i, a);
      d[9 * i + 3 + a] = v(i, a);
      d[9 * i + 6 + a] = u(i, a);
    }
  }
  send(std::move(c));
}

void TrajectoryFile::observe(const Data& d) {
  if (format_ == TrajectoryFormat::None) return;
  if (step_++ % every_ == 0) {
    write(d.t, d.x, d.v, d.u);
    pending_ = false;
    return;
  }
  lastT_ = d.t, lastX_ = d.x, lastV_ = d.v, lastU_ = d.u;
  pending_ = true;
}

void TrajectoryFile::finish() {
  if (format_ == TrajectoryFormat::None) return;
  if (pending_) write(lastT_, lastX_, lastV_, lastU_);
  pending_ = false;
  if (!csvChunk_.bytes.empty()) send(std::move(csvChunk_)), csvChunk_ = {};
  drain();
  if (format_ == TrajectoryFormat::Npy) {
    // The number of samples, now known, into both headers.
    const std::string shape =
        std::to_string(samples_) + ", " + std::to_string(model_.objectCount()) + ", 9";
    const std::string h = npyHeader(shape), ht = npyHeader(std::to_string(samples_) + ",");
    if (std::fseek(out_, 0, SEEK_SET) != 0 ||
        std::fwrite(h.data(), 1, h.size(), out_) != h.size() ||
        std::fseek(times_, 0, SEEK_SET) != 0 ||
        std::fwrite(ht.data(), 1, ht.size(), times_) != ht.size()) {
      throw OutputError(main_->path().string() + ": writing failed (disk full?)");
    }
    if (std::fclose(times_) != 0) throw OutputError(time_->path().string() + ": writing failed");
    times_ = nullptr;
  }
  if (std::fclose(out_) != 0) throw OutputError(main_->path().string() + ": writing failed");
  out_ = nullptr;
  main_->commit();
  if (time_) time_->commit();
}

}  // namespace findpath
