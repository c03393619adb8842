// A small RAII wrapper over the HDF5 C API: the only HDF5 code in navmc.
//
// - Every handle closes itself; objects are move-only.
// - HDF5's own error-stack printing is switched off (H5Eset_auto2); every failure
//   throws h5::Error (a std::runtime_error) naming the file, the object and the
//   innermost HDF5 message.
// - Arrays are row-major (C order): a K x 3 dataset written here reads in h5py as
//   shape (K, 3).
// - Not thread-safe (HDF5 is built serial): use it from one thread, e.g. the one
//   that reduces the trials in order.
// - Files are opened with H5F_CLOSE_STRONG: File::close() closes every object of
//   the file, so a file is complete on disk when close() returns.
// - No HDF5 header here (only analysis/io/*.cpp include HDF5's): an identifier
//   is a std::int64_t (hid_t since HDF5 1.10), a dimension a std::uint64_t (the
//   width of hsize_t); h5.cpp asserts both.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/metrics/ensemble.hpp"

namespace navmc::analysis::h5 {

/// An HDF5 identifier (hid_t).
using Id = std::int64_t;
/// The identifier of nothing (H5I_INVALID_HID).
inline constexpr Id kInvalidId = -1;

/// Dataset dimensions, outermost first (hsize_t values).
using Shape = std::vector<std::uint64_t>;

/// What a dataset or attribute holds, in the file and in memory.
enum class ElementType {
  f64,     ///< IEEE double, little-endian in the file
  i64,     ///< int64, little-endian in the file
  u64,     ///< uint64, little-endian in the file
  string,  ///< variable-length UTF-8 string (memory: const char*)
};

/// Any failure of this layer.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Switches off HDF5's automatic error printing (done by every File factory).
void silence_errors();

/// True once a write, flush or close has failed in this process. HDF5 1.10
/// can crash closing the other objects of a file after a failed write, so
/// from then on no identifier is released (the process is expected to report
/// the error and end; AtomicFile still removes its temporary file).
[[nodiscard]] bool write_failed();

/// Owns one HDF5 identifier; closes it with the matching H5?close.
class Handle {
 public:
  using Closer = int (*)(Id);  ///< H5Dclose, H5Gclose, ... (herr_t is int)
  Handle() = default;
  Handle(Id id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = kInvalidId; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset() noexcept;  ///< closes now (no-op if already closed by H5F_CLOSE_STRONG)
  [[nodiscard]] Id get() const { return id_; }
  [[nodiscard]] bool valid() const;

 private:
  Id id_ = kInvalidId;
  Closer closer_ = nullptr;
};

/// Double data read back: shape and row-major values.
struct Array {
  Shape shape;
  std::vector<double> data;
  [[nodiscard]] std::size_t size() const { return data.size(); }
  [[nodiscard]] double operator()(std::size_t i) const { return data.at(i); }
  [[nodiscard]] double operator()(std::size_t i, std::size_t j) const {
    return data.at(i * shape.at(1) + j);
  }
  [[nodiscard]] double operator()(std::size_t i, std::size_t j, std::size_t k) const {
    return data.at((i * shape.at(1) + j) * shape.at(2) + k);
  }
};

/// int64 data read back.
struct Int64Array {
  Shape shape;
  std::vector<std::int64_t> data;
  [[nodiscard]] std::size_t size() const { return data.size(); }
};

/// Storage options for a dataset. An empty chunk means contiguous storage;
/// deflate > 0 (1..9) needs a chunk and is skipped if the filter is not available.
struct DatasetOptions {
  Shape chunk;
  int deflate = 0;
  bool shuffle = true;  ///< byte shuffle before deflate (better ratio for doubles)
};

/// An HDF5 object (group or dataset) that carries attributes.
class Object {
 public:
  [[nodiscard]] const std::string& file_path() const { return *file_; }
  [[nodiscard]] const std::string& path() const { return path_; }  ///< object path in the file
  [[nodiscard]] Id id() const { return h_.get(); }

  // Attributes; setting an existing attribute replaces it.
  void set_attr(const std::string& key, const std::string& value);
  void set_attr(const std::string& key, const char* value) { set_attr(key, std::string(value)); }
  void set_attr(const std::string& key, double value);
  void set_attr(const std::string& key, std::int64_t value);
  void set_attr(const std::string& key, int value) { set_attr(key, static_cast<std::int64_t>(value)); }
  void set_attr(const std::string& key, std::uint64_t value);
  void set_attr(const std::string& key, const std::vector<std::string>& values);
  void set_attr(const std::string& key, const std::vector<double>& values);

  [[nodiscard]] bool has_attr(const std::string& key) const;
  [[nodiscard]] std::vector<std::string> attr_names() const;
  [[nodiscard]] std::string attr_string(const std::string& key) const;
  [[nodiscard]] std::vector<std::string> attr_strings(const std::string& key) const;
  [[nodiscard]] double attr_double(const std::string& key) const;      ///< any numeric type
  [[nodiscard]] std::int64_t attr_int64(const std::string& key) const; ///< any integer type
  [[nodiscard]] std::uint64_t attr_uint64(const std::string& key) const;
  [[nodiscard]] std::vector<double> attr_doubles(const std::string& key) const;

 protected:
  Object() = default;
  Object(Handle h, std::shared_ptr<const std::string> file, std::string path)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}
  /// Throws Error: "<what> '<object>' in '<file>': <innermost HDF5 message>".
  [[noreturn]] void fail(const std::string& what, const std::string& object) const;
  [[nodiscard]] std::string child_path(const std::string& name) const;
  void write_attr(const std::string& key, ElementType type, const void* data, const Shape& shape);
  Handle open_attr(const std::string& key) const;

  Handle h_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  friend class Group;
  friend class File;
};

/// A dataset: its shape, attributes and contents.
class Dataset : public Object {
 public:
  [[nodiscard]] Shape shape() const;
  [[nodiscard]] Array read() const;            ///< converts any numeric type to double
  [[nodiscard]] Int64Array read_int64() const; ///< converts any integer type to int64
  [[nodiscard]] bool is_integer() const;

 private:
  using Object::Object;
  friend class Group;
};

/// A dataset with an unlimited first dimension: rows of a fixed shape are appended
/// one at a time (N x row_shape), so memory stays flat however many rows are written.
class AppendableDataset : public Object {
 public:
  /// Appends one row of prod(row_shape) doubles (row-major).
  void append(const double* row);
  /// Appends one row of int64 values (dataset created with an int64 type).
  void append(const std::int64_t* row);
  [[nodiscard]] std::uint64_t rows() const { return rows_; }
  [[nodiscard]] const Shape& row_shape() const { return row_shape_; }

 private:
  AppendableDataset(Handle h, std::shared_ptr<const std::string> file, std::string path,
                    Shape row_shape, bool integer)
      : Object(std::move(h), std::move(file), std::move(path)),
        row_shape_(std::move(row_shape)), integer_(integer) {}
  void append_raw(const void* row);  // a row of the dataset's type (integer_: int64, else double)
  Shape row_shape_;
  bool integer_ = false;
  std::uint64_t rows_ = 0;
  friend class Group;
};

/// A group: children, datasets, attributes.
class Group : public Object {
 public:
  /// Creates a child group; intermediate groups of a path "a/b/c" are created too.
  Group create_group(const std::string& name);
  [[nodiscard]] Group open_group(const std::string& name) const;
  /// Opens the child group, creating it (and intermediates) if absent.
  Group require_group(const std::string& name);

  /// True if the (relative or nested) path names an existing link.
  [[nodiscard]] bool exists(const std::string& name) const;
  [[nodiscard]] bool is_group(const std::string& name) const;
  [[nodiscard]] bool is_dataset(const std::string& name) const;
  /// Names of the direct children, in name order.
  [[nodiscard]] std::vector<std::string> children() const;
  /// Removes the child link `name` (group or dataset). @throws Error if there is none.
  void remove(const std::string& name);
  /// Copies the child object `name` (a group with everything under it, or a
  /// dataset, with their attributes) to `dst_name` in `dst`, which may be in
  /// another file (H5Ocopy). @throws Error on failure.
  void copy_to(const std::string& name, Group& dst, const std::string& dst_name) const;

  /// Writes a double dataset of the given shape from row-major data.
  Dataset write(const std::string& name, const double* data, const Shape& shape,
                const DatasetOptions& options = {});
  Dataset write(const std::string& name, const std::vector<double>& values,
                const DatasetOptions& options = {});
  Dataset write(const std::string& name, const Eigen::VectorXd& values,
                const DatasetOptions& options = {});
  Dataset write(const std::string& name, const RowMatrixXd& values,
                const DatasetOptions& options = {});
  /// Writes an int64 dataset.
  Dataset write_int64(const std::string& name, const std::int64_t* data, const Shape& shape,
                      const DatasetOptions& options = {});
  Dataset write_int64(const std::string& name, const std::vector<std::int64_t>& values,
                      const DatasetOptions& options = {});

  /// Creates an extensible dataset of shape (0, row_shape...), chunked along rows
  /// (default chunk: as many rows as fit in 64 KiB, at least one; a row larger than
  /// 1 MiB is split). An empty row_shape gives a 1-D dataset of scalars.
  AppendableDataset create_appendable(const std::string& name, const Shape& row_shape,
                                      const DatasetOptions& options = {}, bool integer = false);

  /// Writes a 1-D dataset of variable-length UTF-8 strings (h5py: .asstr()[...]).
  Dataset write_strings(const std::string& name, const std::vector<std::string>& values);
  [[nodiscard]] std::vector<std::string> read_strings(const std::string& name) const;

  [[nodiscard]] Dataset open_dataset(const std::string& name) const;
  [[nodiscard]] Array read(const std::string& name) const { return open_dataset(name).read(); }
  [[nodiscard]] Int64Array read_int64(const std::string& name) const {
    return open_dataset(name).read_int64();
  }

 private:
  using Object::Object;
  Dataset write_raw(const std::string& name, ElementType type, const void* data, const Shape& shape,
                    const DatasetOptions& options);
  friend class File;
};

/// An open HDF5 file.
class File {
 public:
  /// Creates a file; overwrite = false fails if it exists.
  static File create(const std::filesystem::path& path, bool overwrite = true);
  static File open_read(const std::filesystem::path& path);
  static File open_read_write(const std::filesystem::path& path);
  /// A file in memory only (HDF5's core driver, no backing store); `name`
  /// appears in error messages. image() gives its bytes.
  static File create_in_memory(const std::string& name);
  /// Opens the bytes of a file (image()) read-only, in memory.
  static File open_image(const std::string& bytes, const std::string& name);
  /// The bytes of this file as it would be on disk (flushes it first).
  [[nodiscard]] std::string image();

  File() = default;
  File(File&&) noexcept = default;
  File& operator=(File&&) noexcept = default;
  ~File();

  [[nodiscard]] Group& root() { return root_; }
  [[nodiscard]] const Group& root() const { return root_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] bool is_open() const { return file_.valid(); }
  void flush();
  /// Closes the file and every object opened in it. Throws if HDF5 reports a failure.
  void close();

 private:
  File(Handle file, std::filesystem::path path);
  Handle file_;
  Group root_;
  std::filesystem::path path_;
};

/// Writes a file beside its target and moves it into place only on commit():
/// `<target>.tmp.<pid>` (io::temp_path_for, temp_file.hpp) is created at construction; commit() closes it and renames
/// it over the target (atomic on POSIX file systems); destruction without commit
/// removes the temporary file, so an existing target is never left half-written.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  [[nodiscard]] File& file() { return file_; }
  [[nodiscard]] Group& root() { return file_.root(); }
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  [[nodiscard]] const std::filesystem::path& temp_path() const { return temp_; }
  [[nodiscard]] bool committed() const { return committed_; }
  /// Closes the file and renames it to the target. @throws Error on failure
  /// (the temporary file is then removed by the destructor).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  File file_;
  bool committed_ = false;
};

}  // namespace navmc::analysis::h5
