// RAII wrapper over the HDF5 C API; see h5.hpp.
#include "analysis/io/h5.hpp"

#include <hdf5.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <numeric>
#include <system_error>
#include <type_traits>

#include "analysis/io/temp_file.hpp"

namespace navmc::analysis::h5 {

// h5.hpp spells HDF5's types without <hdf5.h>.
static_assert(std::is_same_v<hid_t, Id>, "h5::Id must be hid_t (int64_t since HDF5 1.10)");
static_assert(H5I_INVALID_HID == kInvalidId, "h5::kInvalidId must be H5I_INVALID_HID");
static_assert(std::is_same_v<herr_t, int>, "Handle::Closer returns herr_t as int");
static_assert(std::is_unsigned_v<hsize_t> && sizeof(hsize_t) == sizeof(Shape::value_type),
              "h5::Shape must hold hsize_t values");

namespace {

// HDF5's dimension type: a Shape passed to (or read from) the library.
using Dims = std::vector<hsize_t>;
Dims dims_of(const Shape& shape) { return {shape.begin(), shape.end()}; }

// The deepest message on HDF5's error stack (the most specific cause), then clears it.
std::string hdf5_message() {
  std::string deepest;
  auto walk = [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
    auto* out = static_cast<std::string*>(data);
    if (e != nullptr && e->desc != nullptr && e->desc[0] != '\0') {
      *out = e->desc;
      if (e->func_name != nullptr) *out += std::string(" (") + e->func_name + ")";
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &deepest);
  H5Eclear2(H5E_DEFAULT);
  return deepest;
}

// Set by the first failed write, flush or close. HDF5 1.10 is not safe to use
// on a file after a failed write: closing its remaining datasets can crash
// (seen: H5D_close after a failed flush of the sieve buffer when the disk is
// full). From then on Handle::reset releases nothing; the process reports the
// error and removes the temporary file (AtomicFile) without touching HDF5.
std::atomic<bool> g_write_failed{false};
std::mutex g_failure_mutex;
std::string g_first_failure;  // HDF5's message of the first failed close

[[noreturn]] void fail_write(const std::string& what, const std::string& object, const std::string& file);

[[noreturn]] void fail_at(const std::string& what, const std::string& object,
                          const std::string& file) {
  std::string msg = "HDF5: " + what;
  if (!object.empty()) msg += " '" + object + "'";
  msg += " in '" + file + "'";
  const std::string detail = hdf5_message();
  if (!detail.empty()) msg += ": " + detail;
  throw Error(msg);
}

[[noreturn]] void fail_write(const std::string& what, const std::string& object, const std::string& file) {
  g_write_failed.store(true);
  fail_at(what, object, file);
}

std::uint64_t element_count(const Shape& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::uint64_t{1}, std::multiplies<>());
}

std::string shape_text(const Shape& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + ")";
}

Handle make_space(const Dims& dims, const Dims* max_dims = nullptr) {
  hid_t id;
  if (dims.empty()) {
    id = H5Screate(H5S_SCALAR);
  } else {
    id = H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                          max_dims != nullptr ? max_dims->data() : nullptr);
  }
  return {id, H5Sclose};
}

Handle make_space(const Shape& shape) { return make_space(dims_of(shape)); }

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

// The file and memory types of an element type; `owned` keeps a string type alive.
struct Types {
  Handle owned;
  hid_t file = H5I_INVALID_HID;
  hid_t memory = H5I_INVALID_HID;
};

Types types_of(ElementType type) {
  switch (type) {
    case ElementType::f64:
      return {Handle(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE};
    case ElementType::i64:
      return {Handle(), H5T_STD_I64LE, H5T_NATIVE_INT64};
    case ElementType::u64:
      return {Handle(), H5T_STD_U64LE, H5T_NATIVE_UINT64};
    case ElementType::string:
      break;
  }
  Types t{string_type()};
  t.file = t.memory = t.owned.get();
  return t;
}

Shape space_shape(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank <= 0) return {};
  Dims dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return {dims.begin(), dims.end()};
}

// Chunk dims clipped to [1, dim]; empty if some dimension is 0 (no chunking possible).
Shape clip_chunk(const Shape& chunk, const Shape& dims) {
  if (chunk.empty()) return {};
  if (chunk.size() != dims.size())
    throw Error("HDF5: chunk rank " + std::to_string(chunk.size()) + " differs from rank " +
                std::to_string(dims.size()));
  Shape c(chunk.size());
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (dims[i] == 0) return {};
    c[i] = std::clamp<std::uint64_t>(chunk[i], 1, dims[i]);
  }
  return c;
}

Handle make_dcpl(const Shape& chunk, const DatasetOptions& options) {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!chunk.empty()) {
    const Dims dims = dims_of(chunk);
    H5Pset_chunk(dcpl.get(), static_cast<int>(dims.size()), dims.data());
    if (options.deflate > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      if (options.shuffle) H5Pset_shuffle(dcpl.get());
      H5Pset_deflate(dcpl.get(), static_cast<unsigned>(std::min(options.deflate, 9)));
    }
  }
  return dcpl;
}

}  // namespace

void silence_errors() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No cleanup at exit: after a failed write (g_write_failed) the library's
    // own H5_term_library crashes closing the file. navmc closes every file it
    // opens through its handles, so nothing is left for that cleanup to do.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

// ---------------------------------------------------------------- Handle

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    closer_ = o.closer_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

bool Handle::valid() const { return id_ >= 0 && H5Iis_valid(id_) > 0; }

bool write_failed() { return g_write_failed.load(); }

void Handle::reset() noexcept {
  if (!g_write_failed.load() && valid() && closer_ != nullptr && closer_(id_) < 0) {
    const std::lock_guard<std::mutex> lock(g_failure_mutex);
    g_first_failure = hdf5_message();
    g_write_failed.store(true);
  }
  id_ = H5I_INVALID_HID;
}

// ---------------------------------------------------------------- Object

void Object::fail(const std::string& what, const std::string& object) const {
  fail_at(what, object, file_ ? *file_ : std::string("?"));
}

std::string Object::child_path(const std::string& name) const {
  if (!name.empty() && name.front() == '/') return name;
  if (path_.empty() || path_ == "/") return "/" + name;
  return path_ + "/" + name;
}

void Object::write_attr(const std::string& key, ElementType type, const void* data, const Shape& shape) {
  const std::string where = path_ + "@" + key;
  const htri_t exists = H5Aexists(h_.get(), key.c_str());
  if (exists < 0) fail("cannot query attribute", where);
  if (exists > 0 && H5Adelete(h_.get(), key.c_str()) < 0) fail("cannot replace attribute", where);
  const Handle space = make_space(shape);
  const Types types = types_of(type);
  const Handle attr(H5Acreate2(h_.get(), key.c_str(), types.file, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                    H5Aclose);
  if (attr.get() < 0) fail("cannot create attribute", where);
  if (element_count(shape) > 0 && H5Awrite(attr.get(), types.memory, data) < 0)
    fail_write("cannot write attribute", where, file_ ? *file_ : std::string("?"));
}

Handle Object::open_attr(const std::string& key) const {
  Handle attr(H5Aopen(h_.get(), key.c_str(), H5P_DEFAULT), H5Aclose);
  if (attr.get() < 0) fail("no attribute", path_ + "@" + key);
  return attr;
}

void Object::set_attr(const std::string& key, const std::string& value) {
  const char* p = value.c_str();
  write_attr(key, ElementType::string, &p, {});
}

void Object::set_attr(const std::string& key, double value) { write_attr(key, ElementType::f64, &value, {}); }

void Object::set_attr(const std::string& key, std::int64_t value) { write_attr(key, ElementType::i64, &value, {}); }

void Object::set_attr(const std::string& key, std::uint64_t value) { write_attr(key, ElementType::u64, &value, {}); }

void Object::set_attr(const std::string& key, const std::vector<std::string>& values) {
  std::vector<const char*> p;
  p.reserve(values.size());
  for (const std::string& s : values) p.push_back(s.c_str());
  write_attr(key, ElementType::string, p.data(), {values.size()});
}

void Object::set_attr(const std::string& key, const std::vector<double>& values) {
  write_attr(key, ElementType::f64, values.data(), {values.size()});
}

bool Object::has_attr(const std::string& key) const {
  const htri_t e = H5Aexists(h_.get(), key.c_str());
  if (e < 0) fail("cannot query attribute", path_ + "@" + key);
  return e > 0;
}

std::vector<std::string> Object::attr_names() const {
  std::vector<std::string> names;
  auto cb = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Aiterate2(h_.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, cb, &names) < 0)
    fail("cannot list attributes of", path_);
  return names;
}

std::vector<std::string> Object::attr_strings(const std::string& key) const {
  const Handle attr = open_attr(key);
  const Handle type(H5Aget_type(attr.get()), H5Tclose);
  const Handle space(H5Aget_space(attr.get()), H5Sclose);
  const std::string where = path_ + "@" + key;
  if (H5Tget_class(type.get()) != H5T_STRING) fail("attribute is not a string", where);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
  std::vector<std::string> out;
  if (n == 0) return out;
  if (H5Tis_variable_str(type.get()) > 0) {
    const Handle mem = string_type();
    std::vector<char*> p(n, nullptr);
    if (H5Aread(attr.get(), mem.get(), p.data()) < 0) fail("cannot read attribute", where);
    for (char* s : p) {
      out.emplace_back(s != nullptr ? s : "");
      if (s != nullptr) H5free_memory(s);
    }
  } else {
    const std::size_t len = H5Tget_size(type.get());
    const Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), len);
    std::vector<char> buf(n * len);
    if (H5Aread(attr.get(), mem.get(), buf.data()) < 0) fail("cannot read attribute", where);
    for (std::size_t i = 0; i < n; ++i) {
      std::string s(buf.data() + i * len, len);
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::string Object::attr_string(const std::string& key) const {
  std::vector<std::string> v = attr_strings(key);
  if (v.size() != 1)
    fail("attribute is not a single string (" + std::to_string(v.size()) + " values)",
         path_ + "@" + key);
  return v.front();
}

std::vector<double> Object::attr_doubles(const std::string& key) const {
  const Handle attr = open_attr(key);
  const Handle space(H5Aget_space(attr.get()), H5Sclose);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
  std::vector<double> out(n);
  if (n > 0 && H5Aread(attr.get(), H5T_NATIVE_DOUBLE, out.data()) < 0)
    fail("cannot read numeric attribute", path_ + "@" + key);
  return out;
}

double Object::attr_double(const std::string& key) const {
  const std::vector<double> v = attr_doubles(key);
  if (v.size() != 1) fail("attribute is not a scalar", path_ + "@" + key);
  return v.front();
}

std::int64_t Object::attr_int64(const std::string& key) const {
  const Handle attr = open_attr(key);
  const Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER) fail("attribute is not an integer", path_ + "@" + key);
  std::int64_t v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &v) < 0) fail("cannot read attribute", path_ + "@" + key);
  return v;
}

std::uint64_t Object::attr_uint64(const std::string& key) const {
  const Handle attr = open_attr(key);
  const Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER) fail("attribute is not an integer", path_ + "@" + key);
  std::uint64_t v = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_UINT64, &v) < 0) fail("cannot read attribute", path_ + "@" + key);
  return v;
}

// ---------------------------------------------------------------- Dataset

Shape Dataset::shape() const {
  const Handle space(H5Dget_space(h_.get()), H5Sclose);
  if (space.get() < 0) fail("cannot get the dataspace of", path_);
  return space_shape(space.get());
}

bool Dataset::is_integer() const {
  const Handle type(H5Dget_type(h_.get()), H5Tclose);
  return H5Tget_class(type.get()) == H5T_INTEGER;
}

Array Dataset::read() const {
  Array a;
  a.shape = shape();
  a.data.resize(element_count(a.shape));
  if (!a.data.empty() &&
      H5Dread(h_.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data.data()) < 0)
    fail("cannot read dataset", path_);
  return a;
}

Int64Array Dataset::read_int64() const {
  if (!is_integer()) fail("dataset is not an integer dataset:", path_);
  Int64Array a;
  a.shape = shape();
  a.data.resize(element_count(a.shape));
  if (!a.data.empty() &&
      H5Dread(h_.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data.data()) < 0)
    fail("cannot read dataset", path_);
  return a;
}

// ---------------------------------------------------------------- AppendableDataset

void AppendableDataset::append(const double* row) {
  if (integer_) fail("double row appended to the int64 dataset", path_);
  append_raw(row);
}

void AppendableDataset::append(const std::int64_t* row) {
  if (!integer_) fail("int64 row appended to the double dataset", path_);
  append_raw(row);
}

void AppendableDataset::append_raw(const void* row) {
  Dims dims{rows_ + 1};
  dims.insert(dims.end(), row_shape_.begin(), row_shape_.end());
  if (H5Dset_extent(h_.get(), dims.data()) < 0) fail_write("cannot extend dataset", path_, file_ ? *file_ : std::string("?"));
  const Handle file_space(H5Dget_space(h_.get()), H5Sclose);
  Dims start(dims.size(), 0);
  start[0] = rows_;
  Dims count = dims;
  count[0] = 1;
  if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                          nullptr) < 0)
    fail("cannot select a row of", path_);
  const Handle mem_space = make_space(count);
  const hid_t mem_type = integer_ ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
  if (H5Dwrite(h_.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, row) < 0)
    fail_write("cannot append a row to", path_, file_ ? *file_ : std::string("?"));
  ++rows_;
}

// ---------------------------------------------------------------- Group

Group Group::create_group(const std::string& name) {
  const Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle g(H5Gcreate2(h_.get(), name.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) fail("cannot create group", child_path(name));
  return Group(std::move(g), file_, child_path(name));
}

Group Group::open_group(const std::string& name) const {
  Handle g(H5Gopen2(h_.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
  if (g.get() < 0) fail("cannot open group", child_path(name));
  return Group(std::move(g), file_, child_path(name));
}

Group Group::require_group(const std::string& name) {
  return is_group(name) ? open_group(name) : create_group(name);
}

bool Group::exists(const std::string& name) const {
  if (name.empty() || name == "/" || name == ".") return true;
  // Check each prefix: H5Lexists fails (instead of returning false) on a missing parent.
  std::string prefix = name.front() == '/' ? "/" : "";
  std::size_t pos = name.front() == '/' ? 1 : 0;
  while (pos <= name.size()) {
    const std::size_t next = std::min(name.find('/', pos), name.size());
    const std::string part = name.substr(pos, next - pos);
    if (!part.empty()) {
      prefix += (prefix.empty() || prefix.back() == '/' ? "" : "/") + part;
      if (H5Lexists(h_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
      }
    }
    pos = next + 1;
  }
  return true;
}

namespace {
H5I_type_t object_type(hid_t loc, const std::string& name) {
  const Handle o(H5Oopen(loc, name.c_str(), H5P_DEFAULT), H5Oclose);
  if (o.get() < 0) {
    H5Eclear2(H5E_DEFAULT);
    return H5I_BADID;
  }
  return H5Iget_type(o.get());
}
}  // namespace

bool Group::is_group(const std::string& name) const {
  return exists(name) && object_type(h_.get(), name) == H5I_GROUP;
}

bool Group::is_dataset(const std::string& name) const {
  return exists(name) && object_type(h_.get(), name) == H5I_DATASET;
}

std::vector<std::string> Group::children() const {
  std::vector<std::string> names;
  auto cb = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Literate(h_.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, cb, &names) < 0)
    fail("cannot list group", path_);
  return names;
}

void Group::remove(const std::string& name) {
  if (H5Ldelete(h_.get(), name.c_str(), H5P_DEFAULT) < 0)
    throw Error("HDF5: cannot remove '" + name + "' from '" + file_path() + "'");
}

void Group::copy_to(const std::string& name, Group& dst, const std::string& dst_name) const {
  if (H5Ocopy(h_.get(), name.c_str(), dst.h_.get(), dst_name.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
    throw Error("HDF5: cannot copy '" + child_path(name) + "' of '" + file_path() + "' to '" + dst.child_path(dst_name) +
                "' of '" + dst.file_path() + "'");
}

Dataset Group::write_raw(const std::string& name, ElementType type, const void* data, const Shape& shape,
                         const DatasetOptions& options) {
  const std::string where = child_path(name);
  const Handle space = make_space(shape);
  const Types types = types_of(type);
  const Handle dcpl = make_dcpl(clip_chunk(options.chunk, shape), options);
  const Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle d(H5Dcreate2(h_.get(), name.c_str(), types.file, space.get(), lcpl.get(), dcpl.get(),
                      H5P_DEFAULT),
           H5Dclose);
  if (d.get() < 0) fail("cannot create dataset " + shape_text(shape), where);
  if (element_count(shape) > 0 &&
      H5Dwrite(d.get(), types.memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail_write("cannot write dataset", where, file_ ? *file_ : std::string("?"));
  return Dataset(std::move(d), file_, where);
}

Dataset Group::write(const std::string& name, const double* data, const Shape& shape,
                     const DatasetOptions& options) {
  return write_raw(name, ElementType::f64, data, shape, options);
}

Dataset Group::write(const std::string& name, const std::vector<double>& values,
                     const DatasetOptions& options) {
  return write(name, values.data(), {values.size()}, options);
}

Dataset Group::write(const std::string& name, const Eigen::VectorXd& values,
                     const DatasetOptions& options) {
  return write(name, values.data(), {static_cast<std::uint64_t>(values.size())}, options);
}

Dataset Group::write(const std::string& name, const RowMatrixXd& values,
                     const DatasetOptions& options) {
  return write(name, values.data(),
               {static_cast<std::uint64_t>(values.rows()), static_cast<std::uint64_t>(values.cols())}, options);
}

Dataset Group::write_int64(const std::string& name, const std::int64_t* data, const Shape& shape,
                           const DatasetOptions& options) {
  return write_raw(name, ElementType::i64, data, shape, options);
}

Dataset Group::write_int64(const std::string& name, const std::vector<std::int64_t>& values,
                           const DatasetOptions& options) {
  return write_int64(name, values.data(), {values.size()}, options);
}

AppendableDataset Group::create_appendable(const std::string& name, const Shape& row_shape,
                                           const DatasetOptions& options, bool integer) {
  const std::string where = child_path(name);
  for (std::uint64_t d : row_shape)
    if (d == 0) fail("appendable dataset with an empty row shape " + shape_text(row_shape), where);
  Shape dims{0};
  dims.insert(dims.end(), row_shape.begin(), row_shape.end());
  Dims max_dims = dims_of(dims);
  max_dims[0] = H5S_UNLIMITED;
  Shape chunk;
  if (!options.chunk.empty()) {
    if (options.chunk.size() != dims.size()) fail("chunk rank differs from the rank of", where);
    chunk = options.chunk;
    chunk[0] = std::max<std::uint64_t>(chunk[0], 1);
    for (std::size_t i = 1; i < dims.size(); ++i) chunk[i] = std::clamp<std::uint64_t>(chunk[i], 1, dims[i]);
  } else {
    // Rows per chunk: as many as fit in 64 KiB (at least one); a row larger than
    // 1 MiB is split along its largest dimension.
    chunk = dims;
    const std::uint64_t row_elements = element_count(row_shape);
    chunk[0] = std::max<std::uint64_t>(1, (std::uint64_t{1} << 16) / (8 * row_elements));
    constexpr std::uint64_t max_elements = (std::uint64_t{1} << 20) / 8;
    while (element_count(chunk) > max_elements && chunk.size() > 1) {
      auto largest = std::max_element(chunk.begin() + 1, chunk.end());
      *largest = (*largest + 1) / 2;
    }
  }
  const Handle space = make_space(dims_of(dims), &max_dims);
  const Handle dcpl = make_dcpl(chunk, options);
  const Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  const hid_t file_type = integer ? H5T_STD_I64LE : H5T_IEEE_F64LE;
  Handle d(H5Dcreate2(h_.get(), name.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(),
                      H5P_DEFAULT),
           H5Dclose);
  if (d.get() < 0) fail("cannot create appendable dataset", where);
  return AppendableDataset(std::move(d), file_, where, row_shape, integer);
}

Dataset Group::write_strings(const std::string& name, const std::vector<std::string>& values) {
  std::vector<const char*> p;
  p.reserve(values.size());
  for (const std::string& v : values) p.push_back(v.c_str());
  return write_raw(name, ElementType::string, p.data(), {values.size()}, {});
}

std::vector<std::string> Group::read_strings(const std::string& name) const {
  const Dataset d = open_dataset(name);
  const Handle type(H5Dget_type(d.id()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0)
    fail("not a variable-length string dataset:", child_path(name));
  const Handle space(H5Dget_space(d.id()), H5Sclose);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get()));
  std::vector<char*> p(n, nullptr);
  const Handle mem = string_type();
  if (n > 0 && H5Dread(d.id(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0)
    fail("cannot read dataset", child_path(name));
  std::vector<std::string> out;
  out.reserve(n);
  for (char* c : p) {
    out.emplace_back(c != nullptr ? c : "");
    if (c != nullptr) H5free_memory(c);
  }
  return out;
}

Dataset Group::open_dataset(const std::string& name) const {
  Handle d(H5Dopen2(h_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (d.get() < 0) fail("cannot open dataset", child_path(name));
  return Dataset(std::move(d), file_, child_path(name));
}

// ---------------------------------------------------------------- File

namespace {
Handle strong_close_fapl() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  return fapl;
}
}  // namespace

File::File(Handle file, std::filesystem::path path) : file_(std::move(file)), path_(std::move(path)) {
  auto name = std::make_shared<const std::string>(path_.string());
  Handle root(H5Gopen2(file_.get(), "/", H5P_DEFAULT), H5Gclose);
  if (root.get() < 0) fail_at("cannot open the root group", "/", *name);
  root_ = Group(std::move(root), name, "/");
}

File File::create(const std::filesystem::path& path, bool overwrite) {
  silence_errors();
  const Handle fapl = strong_close_fapl();
  Handle f(H5Fcreate(path.c_str(), overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()),
           H5Fclose);
  if (f.get() < 0) fail_at("cannot create file", "", path.string());  // nothing open to poison
  return File(std::move(f), path);
}

File File::open_read(const std::filesystem::path& path) {
  silence_errors();
  const Handle fapl = strong_close_fapl();
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (f.get() < 0) fail_at("cannot open file for reading", "", path.string());
  return File(std::move(f), path);
}

File File::open_read_write(const std::filesystem::path& path) {
  silence_errors();
  const Handle fapl = strong_close_fapl();
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose);
  if (f.get() < 0) fail_at("cannot open file for writing", "", path.string());
  return File(std::move(f), path);
}

namespace {
Handle core_fapl() {
  Handle fapl = strong_close_fapl();
  H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, /*backing_store=*/0);
  return fapl;
}
}  // namespace

File File::create_in_memory(const std::string& name) {
  silence_errors();
  const Handle fapl = core_fapl();
  Handle f(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (f.get() < 0) fail_at("cannot create file in memory", "", name);
  return File(std::move(f), name);
}

File File::open_image(const std::string& bytes, const std::string& name) {
  silence_errors();
  const Handle fapl = core_fapl();
  if (H5Pset_file_image(fapl.get(), const_cast<char*>(bytes.data()), bytes.size()) < 0)
    fail_at("cannot take the file image", "", name);
  Handle f(H5Fopen(name.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (f.get() < 0) fail_at("cannot open the file image", "", name);
  return File(std::move(f), name);
}

std::string File::image() {
  flush();
  const ssize_t n = H5Fget_file_image(file_.get(), nullptr, 0);
  if (n < 0) fail_at("cannot get the file image", "", path_.string());
  std::string bytes(static_cast<std::size_t>(n), '\0');
  if (H5Fget_file_image(file_.get(), bytes.data(), bytes.size()) != n)
    fail_at("cannot get the file image", "", path_.string());
  return bytes;
}

File::~File() {
  root_.h_.reset();
  file_.reset();
}

void File::flush() {
  if (!file_.valid()) return;
  if (H5Fflush(file_.get(), H5F_SCOPE_LOCAL) < 0) fail_write("cannot flush file", "", path_.string());
}

void File::close() {
  if (!file_.valid()) return;
  if (write_failed()) {  // see g_write_failed: leave HDF5 alone
    file_ = Handle();
    std::string detail;
    {
      const std::lock_guard<std::mutex> lock(g_failure_mutex);
      detail = g_first_failure;
    }
    throw Error("HDF5: cannot write '" + path_.string() + "'" + (detail.empty() ? "" : ": " + detail));
  }
  root_.h_.reset();
  const hid_t id = file_.get();
  const herr_t status = H5Fclose(id);
  file_ = Handle();  // already closed
  if (status < 0) fail_write("cannot close file", "", path_.string());
}

// ---------------------------------------------------------------- AtomicFile

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  temp_ = io::temp_path_for(target_);
  try {
    file_ = File::create(temp_, /*overwrite=*/true);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);  // whatever stands at the temporary's name is ours to remove
    throw;
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  try {
    if (!write_failed()) file_.close();  // after a failed write HDF5 is left alone (see g_write_failed)
  } catch (...) {  // nothing to do: the temporary is removed below
  }
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void AtomicFile::commit() {
  if (committed_) return;
  file_.close();
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec)
    throw Error("HDF5: cannot move '" + temp_.string() + "' to '" + target_.string() +
                "': " + ec.message());
  committed_ = true;
}

}  // namespace navmc::analysis::h5
