#include "nn/archive.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#if __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the archive format is little-endian; this build would need byte swapping"
#endif

namespace mdpo::nn {

namespace {

constexpr std::uint32_t kMaxName = 4096;

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i)
    h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ULL;
  return h;
}

template <class T>
void append_pod(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

std::size_t dtype_size(TensorArchive::DType d) {
  switch (d) {
    case TensorArchive::DType::kF32:
      return 4;
    case TensorArchive::DType::kBytes:
      return 1;
    default:
      return 8;
  }
}

const char* dtype_name(TensorArchive::DType d) {
  switch (d) {
    case TensorArchive::DType::kF32:
      return "f32";
    case TensorArchive::DType::kF64:
      return "f64";
    case TensorArchive::DType::kI64:
      return "i64";
    case TensorArchive::DType::kBytes:
      return "bytes";
  }
  return "?";
}

template <class T>
constexpr TensorArchive::DType dtype_of() {
  return sizeof(T) == 4 ? TensorArchive::DType::kF32 : TensorArchive::DType::kF64;
}

// Reads fields from a byte string, reporting truncation by what it was reading.
class Reader {
 public:
  Reader(const std::string& bytes, std::size_t end) : bytes_(bytes), end_(end) {}
  std::size_t left() const { return end_ - pos_; }
  bool take(void* out, std::size_t n) {
    if (n > left()) return false;
    std::memcpy(out, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool take_string(std::string& out, std::size_t n) {
    if (n > left()) return false;
    out.assign(bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }

 private:
  const std::string& bytes_;
  std::size_t end_, pos_ = 0;
};

}  // namespace

void TensorArchive::fail(const std::string& problem) const {
  throw FormatError(origin_ + ": " + problem);
}

void TensorArchive::add(const std::string& name, Entry e) {
  if (name.empty() || name.size() > kMaxName) {
    throw std::invalid_argument("archive: tensor names must have 1 to 4096 characters");
  }
  if (!entries_.count(name)) order_.push_back(name);
  entries_[name] = std::move(e);
}

template <class T>
void TensorArchive::put(const std::string& name, const Matrix<T>& m) {
  Entry e{dtype_of<T>(), m.rows(), m.cols(), {}};
  if (m.size() > 0) {
    e.data.assign(reinterpret_cast<const char*>(m.data()),
                  sizeof(T) * static_cast<std::size_t>(m.size()));
  }
  add(name, std::move(e));
}

void TensorArchive::put_int(const std::string& name, std::int64_t value) {
  Entry e{DType::kI64, 1, 1, {}};
  append_pod(e.data, value);
  add(name, std::move(e));
}

std::pair<Index, Index> TensorArchive::shape(const std::string& name) const {
  const Entry& e = entry(name);
  return {e.rows, e.cols};
}

void TensorArchive::put_string(const std::string& name, const std::string& value) {
  add(name, Entry{DType::kBytes, static_cast<Index>(value.size()), 1, value});
}

std::string TensorArchive::get_string(const std::string& name) const {
  const Entry& e = entry(name);
  if (e.dtype != DType::kBytes)
    fail("tensor '" + name + "' is " + dtype_name(e.dtype) + ", expected bytes");
  return e.data;
}

const TensorArchive::Entry& TensorArchive::entry(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) fail("no tensor '" + name + "'");
  return it->second;
}

template <class T>
void TensorArchive::check(const std::string& name, Index rows, Index cols) const {
  const Entry& e = entry(name);
  if (e.dtype != dtype_of<T>()) {
    fail("tensor '" + name + "' is " + dtype_name(e.dtype) + ", expected " +
         dtype_name(dtype_of<T>()));
  }
  if (e.rows != rows || e.cols != cols) {
    fail("tensor '" + name + "' is " + ad::shape_str(e.rows, e.cols) + " in the file but " +
         ad::shape_str(rows, cols) + " here");
  }
}

template <class T>
void TensorArchive::get(const std::string& name, Matrix<T>& out) const {
  check<T>(name, out.rows(), out.cols());
  const Entry& e = entry(name);
  if (!e.data.empty()) std::memcpy(out.data(), e.data.data(), e.data.size());  // no null memcpy
}

std::int64_t TensorArchive::get_int(const std::string& name) const {
  const Entry& e = entry(name);
  if (e.dtype != DType::kI64)
    fail("tensor '" + name + "' is " + dtype_name(e.dtype) + ", expected i64");
  std::int64_t v;
  std::memcpy(&v, e.data.data(), sizeof v);
  return v;
}

std::string TensorArchive::serialize() const {
  std::string out(kMagic, sizeof kMagic);
  append_pod(out, kVersion);
  append_pod(out, static_cast<std::uint64_t>(order_.size()));
  for (const std::string& name : order_) {
    const Entry& e = entries_.at(name);
    append_pod(out, static_cast<std::uint32_t>(name.size()));
    out += name;
    append_pod(out, static_cast<std::uint8_t>(e.dtype));
    append_pod(out, static_cast<std::uint64_t>(e.rows));
    append_pod(out, static_cast<std::uint64_t>(e.cols));
    out += e.data;
  }
  append_pod(out, fnv1a(out.data(), out.size()));
  return out;
}

TensorArchive TensorArchive::parse(const std::string& bytes, const std::string& origin) {
  TensorArchive a;
  a.origin_ = origin;
  constexpr std::size_t kHeader = sizeof kMagic + 4 + 8;
  if (bytes.size() < kHeader + 8) {
    a.fail("truncated: " + std::to_string(bytes.size()) + " bytes, less than an empty archive");
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    a.fail("not an mdpo archive (bad magic number)");
  Reader r(bytes, bytes.size() - 8);  // the checksum is the last 8 bytes
  char magic[sizeof kMagic];
  std::uint32_t version = 0;
  std::uint64_t count = 0;
  r.take(magic, sizeof magic);
  r.take(&version, 4);
  r.take(&count, 8);
  if (version != kVersion) {
    a.fail("archive version " + std::to_string(version) +
           " is not supported (this build reads version " + std::to_string(kVersion) + ")");
  }
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::string where = "entry " + std::to_string(k);
    std::uint32_t len;
    std::string name;
    std::uint8_t dtype;
    std::uint64_t rows, cols;
    if (!r.take(&len, 4)) a.fail("truncated in " + where);
    if (len == 0 || len > kMaxName)
      a.fail("corrupted: " + where + " has a name of " + std::to_string(len) + " bytes");
    if (!r.take_string(name, len) || !r.take(&dtype, 1) || !r.take(&rows, 8) || !r.take(&cols, 8)) {
      a.fail("truncated in " + where);
    }
    if (dtype < 1 || dtype > 4)
      a.fail("corrupted: tensor '" + name + "' has type code " + std::to_string(dtype));
    const std::size_t size = dtype_size(static_cast<DType>(dtype));
    // Shapes beyond the bytes left are caught before anything is allocated for them.
    if (rows > (1ULL << 31) || cols > (1ULL << 31) || rows * cols > r.left() / size) {
      a.fail("truncated: tensor '" + name + "' (" + std::to_string(rows) + "x" +
             std::to_string(cols) + ") needs " + std::to_string(rows * cols * size) + " bytes, " +
             std::to_string(r.left()) + " left");
    }
    Entry e{static_cast<DType>(dtype), static_cast<Index>(rows), static_cast<Index>(cols), {}};
    r.take_string(e.data, rows * cols * size);
    if (a.entries_.count(name)) a.fail("corrupted: tensor '" + name + "' appears twice");
    a.add(name, std::move(e));
  }
  if (r.left() != 0)
    a.fail("corrupted: " + std::to_string(r.left()) + " bytes after the last tensor");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (stored != fnv1a(bytes.data(), bytes.size() - 8)) a.fail("corrupted: checksum mismatch");
  return a;
}

void TensorArchive::save(const std::string& path) const { write_file_atomic(path, serialize()); }

TensorArchive TensorArchive::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw FormatError(path + ": read error");
  return parse(s.str(), path);
}

template <class T>
void save_parameters(TensorArchive& archive, const std::string& prefix,
                     const ConstParameterList<T>& list) {
  for (const Param<T>* p : list) {
    if (archive.contains(prefix + p->name)) {
      throw std::invalid_argument("save_parameters: two parameters named '" + prefix + p->name +
                                  "'");
    }
    archive.put(prefix + p->name, p->value);
  }
}

template <class T>
void load_parameters(const TensorArchive& archive, const std::string& prefix,
                     const ParameterSet<T>& set) {
  for (const Param<T>* p : set)
    archive.check_finite<T>(prefix + p->name, p->value.rows(), p->value.cols());
  for (Param<T>* p : set) archive.get(prefix + p->name, p->value);
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + what + ": " + reason);
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("open");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      fail("write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync");
  }
  if (::close(fd) != 0) fail("close");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
}

template void TensorArchive::put(const std::string&, const Matrix<float>&);
template void TensorArchive::put(const std::string&, const Matrix<double>&);
template <class T>
void TensorArchive::check_finite(const std::string& name, Index rows, Index cols) const {
  check<T>(name, rows, cols);
  Matrix<T> m(rows, cols);
  get(name, m);
  if (!m.allFinite()) fail("tensor '" + name + "' holds NaN or infinity");
}

bool TensorArchive::all_finite(const std::string& name) const {
  const Entry& e = entry(name);
  auto finite = [&](auto zero) {
    using S = decltype(zero);
    const std::size_t n = e.data.size() / sizeof(S);
    for (std::size_t i = 0; i < n; ++i) {
      S v;
      std::memcpy(&v, e.data.data() + i * sizeof(S), sizeof(S));
      if (!std::isfinite(v)) return false;
    }
    return true;
  };
  if (e.dtype == DType::kF32) return finite(0.0f);
  if (e.dtype == DType::kF64) return finite(0.0);
  return true;
}

template void TensorArchive::check_finite<float>(const std::string&, Index, Index) const;
template void TensorArchive::check_finite<double>(const std::string&, Index, Index) const;
template void TensorArchive::check<float>(const std::string&, Index, Index) const;
template void TensorArchive::check<double>(const std::string&, Index, Index) const;
template void TensorArchive::get(const std::string&, Matrix<float>&) const;
template void TensorArchive::get(const std::string&, Matrix<double>&) const;
template void save_parameters(TensorArchive&, const std::string&, const ConstParameterList<float>&);
template void save_parameters(TensorArchive&, const std::string&,
                              const ConstParameterList<double>&);
template void load_parameters(const TensorArchive&, const std::string&, const ParameterSet<float>&);
template void load_parameters(const TensorArchive&, const std::string&,
                              const ParameterSet<double>&);

}  // namespace mdpo::nn
