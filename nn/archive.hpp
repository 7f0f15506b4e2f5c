// A tensor archive: named tensors (and integers) saved to one binary file with a magic number,
// a version, every tensor's name, type and shape, and a checksum; the format is in
// nn/FORMAT.md. Loading validates the whole file before anything is handed out; loading into
// a parameter set checks every tensor before it changes any, so a network is never half-filled.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "nn/parameters.hpp"

namespace mdpo::nn {

// A file that is not a valid archive, or does not fit what is loaded from it. The message
// names the file and the problem, on one line.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TensorArchive {
 public:
  static constexpr char kMagic[8] = {'M', 'D', 'P', 'O', 'A', 'R', 'C', 'H'};
  static constexpr std::uint32_t kVersion = 1;
  enum class DType : std::uint8_t { kF32 = 1, kF64 = 2, kI64 = 3, kBytes = 4 };

  template <class T>
  void put(const std::string& name, const Matrix<T>& m);
  void put_int(const std::string& name, std::int64_t value);
  void put_string(const std::string& name, const std::string& value);  // rows = length, cols = 1

  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  std::vector<std::string> names() const { return order_; }
  // The stored shape of a tensor (rows, cols); throws FormatError if there is none.
  std::pair<Index, Index> shape(const std::string& name) const;
  // Throws FormatError unless `name` is a T tensor of shape rows x cols.
  template <class T>
  void check(const std::string& name, Index rows, Index cols) const;
  // check(), and FormatError if an entry is NaN or infinite: what a network or optimizer can hold.
  template <class T>
  void check_finite(const std::string& name, Index rows, Index cols) const;
  // Whether a float or double tensor holds no NaN or infinity (true for integers and strings).
  bool all_finite(const std::string& name) const;
  // Copies into `out`, which must already have the stored shape.
  template <class T>
  void get(const std::string& name, Matrix<T>& out) const;
  std::int64_t get_int(const std::string& name) const;
  std::string get_string(const std::string& name) const;

  // Atomic: written to a temporary file in the same folder, then renamed over `path`.
  void save(const std::string& path) const;
  static TensorArchive load(const std::string& path);
  std::string serialize() const;
  static TensorArchive parse(const std::string& bytes, const std::string& origin);

 private:
  struct Entry {
    DType dtype;
    Index rows, cols;
    std::string data;  // rows * cols little-endian scalars, column-major
  };
  void add(const std::string& name, Entry e);
  const Entry& entry(const std::string& name) const;
  [[noreturn]] void fail(const std::string& problem) const;

  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;  // insertion order, kept in the file
  std::string origin_ = "archive";  // the file name, for messages
};

// Parameter sets in archives, each parameter under prefix + its name.
template <class T>
void save_parameters(TensorArchive& archive, const std::string& prefix,
                     const ConstParameterList<T>& list);
template <class T>
void save_parameters(TensorArchive& archive, const std::string& prefix,
                     const ParameterSet<T>& set) {
  save_parameters(archive, prefix, ConstParameterList<T>(set.begin(), set.end()));
}
// Checks every tensor (present, type, shape) before it assigns any.
template <class T>
void load_parameters(const TensorArchive& archive, const std::string& prefix,
                     const ParameterSet<T>& set);

// Writes `bytes` to `path` atomically (temporary file, fsync, rename): a reader sees the old
// file or the new one, never a part. Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace mdpo::nn
