#include "findpath/io/trajectory_file.hpp"

#include "findpath/io/csv.hpp"

#include <charconv>
#include <cstring>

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

constexpr size_t kFlushBytes = 1 << 20;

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
  if (csv) {
    put("t,object,x,y,z,vx,vy,vz,ux,uy,uz\n");
    for (int i = 0; i < model.objectCount(); ++i) names_.push_back(csvField(model.objectName(i)));
  } else {
    put(npyHeader("0, " + std::to_string(model.objectCount()) + ", 9"));
    time_ = std::make_unique<AtomicFile>(dir / "time.npy");
    times_ = std::fopen(time_->temp().c_str(), "wb");
    if (!times_) throw OutputError(time_->path().string() + ": cannot be written");
    const std::string h = npyHeader("0,");
    std::fwrite(h.data(), 1, h.size(), times_);
  }
}

TrajectoryFile::~TrajectoryFile() {
  if (out_) std::fclose(out_);
  if (times_) std::fclose(times_);
}

void TrajectoryFile::put(const std::string& bytes) {
  buffer_ += bytes;
  if (buffer_.size() < kFlushBytes) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), out_) != buffer_.size()) {
    throw OutputError(main_->path().string() + ": writing failed (disk full?)");
  }
  buffer_.clear();
}

void TrajectoryFile::write(double t, const Points& x, const Points& v, const Points& u) {
  const int n = model_.objectCount();
  ++samples_;
  if (format_ == TrajectoryFormat::Csv) {
    std::string rows;
    rows.reserve(static_cast<size_t>(n) * 160);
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
    put(rows);
    return;
  }
  // One sample: n rows of x, y, z, vx, vy, vz, ux, uy, uz (C order).
  std::string bytes(static_cast<size_t>(n) * 9 * sizeof(double), '\0');
  auto* d = reinterpret_cast<double*>(bytes.data());
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      d[9 * i + a] = x(i, a);
      d[9 * i + 3 + a] = v(i, a);
      d[9 * i + 6 + a] = u(i, a);
    }
  }
  put(bytes);
  if (std::fwrite(&t, sizeof t, 1, times_) != 1) {
    throw OutputError(time_->path().string() + ": writing failed (disk full?)");
  }
}

void TrajectoryFile::observe(const RunData& d) {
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
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), out_) != buffer_.size()) {
    throw OutputError(main_->path().string() + ": writing failed (disk full?)");
  }
  buffer_.clear();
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
