// H5File: RAII over the HDF5 C library for float64/int64 datasets and scalar root attributes, with
// one-line InputErrors that name the file and the object.
#include "diskgrav/h5_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "diskgrav/atomic_output.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/memory.hpp"

namespace diskgrav {

static_assert(sizeof(long long) >= sizeof(hid_t), "H5File stores an hid_t in a long long");

namespace {

// The system's reason behind the HDF5 failure just reported: HDF5's file drivers record errno in
// their message ("..., errno = 28, error message = 'No space left on device', ..."), deepest first;
// 0 when none is there. Read at once: the next HDF5 call clears the stack.
int hdf5_errno() {
  int found = 0;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD,
           [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
             const char* at = e->desc ? std::strstr(e->desc, "errno = ") : nullptr;
             if (at && *static_cast<int*>(data) == 0) *static_cast<int*>(data) = std::atoi(at + 8);
             return 0;
           },
           &found);
  return found;
}

// " (No space left on device)" for the failure just reported, or "" when HDF5 names no reason.
std::string hdf5_reason() {
  const int err = hdf5_errno();
  return err ? std::string(" (") + std::strerror(err) + ")" : std::string();
}

// A failed create is the caller's (a missing or unwritable folder: InputError) or the machine's (a
// full disk, an I/O error: EnvironmentError).
[[noreturn]] void throw_create_failure(const std::string& message) {
  const int err = hdf5_errno();
  const std::string text = message + (err ? std::string(" (") + std::strerror(err) + ")" : std::string());
  if (err == 0 || err == ENOENT || err == ENOTDIR || err == EACCES || err == EISDIR || err == ENAMETOOLONG)
    throw InputError(text);
  throw EnvironmentError(text);
}

// Runs at load time as well, so that no HDF5 call precedes it.
[[maybe_unused]] const bool hdf5_prepared = (prepare_hdf5(), true);

// Owns one HDF5 identifier (dataset, dataspace, datatype, attribute, property list) and closes it
// with the matching H5?close, so every early return or throw below releases what it opened.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now and reports the close's result (a written dataset's close can fail on a full disk);
  // the handle is released whatever the result, so nothing calls HDF5 on it again.
  herr_t close() { return closer_(std::exchange(id_, -1)); }

 private:
  hid_t id_;
  Closer closer_;
};

std::size_t product(const std::vector<std::size_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
}

// The float64 values a read of SHAPE needs, refused (InputError) before allocating when their count
// overflows or their bytes exceed the memory available: a crafted file can declare any shape, and a
// chunked dataset that was never written stays tiny on disk whatever its shape.
std::size_t checked_values(const std::vector<std::size_t>& shape, const std::string& what) {
  std::size_t values = 1;
  for (std::size_t d : shape)
    if (__builtin_mul_overflow(values, d, &values) || values > (std::size_t{1} << 60))
      throw InputError(what + " declares more values than any machine holds");
  require_memory(values * sizeof(double), what);
  return values;
}

// "FILE: dataset '/NAME'" / "FILE: attribute 'NAME'": the subject of every message below.
std::string dataset_label(const std::string& name) {
  return "dataset '" + (name.starts_with('/') ? name : "/" + name) + "'";
}
std::string attribute_label(const std::string& name) { return "attribute '" + name + "'"; }

const char* class_name(H5T_class_t cls) {
  switch (cls) {
    case H5T_INTEGER: return "integer";
    case H5T_FLOAT: return "float";
    case H5T_STRING: return "string";
    case H5T_BITFIELD: return "bitfield";
    case H5T_OPAQUE: return "opaque";
    case H5T_COMPOUND: return "compound";
    case H5T_REFERENCE: return "reference";
    case H5T_ENUM: return "enum";
    case H5T_VLEN: return "variable-length sequence";
    case H5T_ARRAY: return "array";
    default: return "unknown type";
  }
}

bool is_numeric(H5T_class_t cls) { return cls == H5T_INTEGER || cls == H5T_FLOAT; }

// The type stored in the file (little-endian, as h5py and most writers do) and the native type in
// memory, per C++ element type.
template <typename T>
struct H5Types;
template <>
struct H5Types<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct H5Types<std::int64_t> {
  static hid_t file() { return H5T_STD_I64LE; }
  static hid_t memory() { return H5T_NATIVE_INT64; }
};

// A variable-length string type; UTF-8 is what we write, and what h5py reads back as a Python str.
Handle variable_string_type(H5T_cset_t cset = H5T_CSET_UTF8) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), cset);
  return type;
}

// Whether the file carries the HDF5 signature (so it is one, but HDF5 could not open it).
bool has_hdf5_signature(const std::filesystem::path& path) {
#if H5_VERSION_GE(1, 12, 0)
  return H5Fis_accessible(path.c_str(), H5P_DEFAULT) > 0;
#else
  return H5Fis_hdf5(path.c_str()) > 0;
#endif
}

// A dataset opened for reading, with its dimensions: the one place that checks it exists.
struct OpenDataset {
  Handle dataset;
  std::vector<std::size_t> shape;
  std::string what;  // "FILE: dataset '/NAME'"
};

OpenDataset open_dataset(hid_t file, const std::string& file_name, const std::string& name) {
  std::string what = file_name + ": " + dataset_label(name);
  // H5Lexists fails (< 0) rather than answering false when an intermediate group is missing.
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(file_name + ": missing " + dataset_label(name));
  Handle dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) throw InputError(what + " is not a dataset");
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = std::max(0, H5Sget_simple_extent_ndims(space.get()));  // 0: scalar or null
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return {std::move(dataset), std::vector<std::size_t>(dims.begin(), dims.end()), std::move(what)};
}

// Reads a numeric dataset of the given rank as float64 (HDF5 converts integer and float32 data on
// reading) and stores its dimensions in *shape. With `rows` (first row, count), only those rows of a
// rank-2 dataset are read (a hyperslab: a slab-decomposed rank reads just its own).
std::vector<double> read_float64(hid_t file, const std::string& file_name, const std::string& name,
                                 std::size_t rank, std::vector<std::size_t>* shape,
                                 const std::pair<std::size_t, std::size_t>* rows = nullptr) {
  const OpenDataset d = open_dataset(file, file_name, name);
  Handle type(H5Dget_type(d.dataset.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (!is_numeric(cls))
    throw InputError(d.what + " is not numeric (stored as " + class_name(cls) + ")");
  if (d.shape.size() != rank)
    throw InputError(d.what + " has rank " + std::to_string(d.shape.size()) + ", expected " +
                     std::to_string(rank));
  *shape = d.shape;
  if (!rows) {
    std::vector<double> data(checked_values(d.shape, d.what));
    if (!data.empty() && H5Dread(d.dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                 data.data()) < 0)
      throw InputError(d.what + " cannot be read as float64");
    return data;
  }
  if (rank != 2 || rows->first + rows->second > d.shape[0])
    throw InputError(d.what + ": rows " + std::to_string(rows->first) + " .. " +
                     std::to_string(rows->first + rows->second) + " lie outside its " + std::to_string(d.shape[0]));
  std::vector<double> data(checked_values({rows->second, d.shape[1]}, d.what));
  if (data.empty()) return data;
  const hsize_t start[2] = {rows->first, 0}, count[2] = {rows->second, d.shape[1]};
  Handle file_space(H5Dget_space(d.dataset.get()), H5Sclose);
  Handle memory_space(H5Screate_simple(2, count, nullptr), H5Sclose);
  if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
      H5Dread(d.dataset.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, data.data()) < 0)
    throw InputError(d.what + " cannot be read as float64");
  return data;
}

// Writes a new dataset (contiguous: no chunking or compression); parent groups are created as needed.
template <typename T>
void write_dataset(hid_t file, const std::string& file_name, const std::string& name,
                   std::span<const T> data, const std::vector<std::size_t>& shape) {
  const std::string what = file_name + ": " + dataset_label(name);
  if (shape.empty()) throw std::invalid_argument(what + ": shape has no dimensions");
  const std::size_t count = product(shape);
  if (count != data.size())
    throw std::invalid_argument(what + ": " + std::to_string(data.size()) +
                                " values do not fill a shape of " + std::to_string(count));
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0)
    throw std::invalid_argument(what + " already exists");

  // The data's size is known: refuse now what the disk cannot hold, rather than fail mid-write.
  const std::filesystem::path file_path(file_name);
  require_free_space(file_path.has_parent_path() ? file_path.parent_path() : ".", count * sizeof(T), what);

  const std::vector<hsize_t> dims(shape.begin(), shape.end());
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle link_props(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(link_props.get(), 1);
  Handle dataset(H5Dcreate2(file, name.c_str(), H5Types<T>::file(), space.get(), link_props.get(),
                            H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) throw EnvironmentError(what + " cannot be created" + hdf5_reason());
  if (count > 0 && H5Dwrite(dataset.get(), H5Types<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                            data.data()) < 0)
    throw EnvironmentError(what + " cannot be written" + hdf5_reason());
  if (dataset.close() < 0) throw EnvironmentError(what + " cannot be closed" + hdf5_reason());
}

// A root attribute opened for reading: the one place that checks it exists and holds one value, and
// (require) that its stored type is one the caller accepts.
struct OpenAttribute {
  Handle attribute;
  Handle type;
  H5T_class_t cls;
  std::string what;  // "FILE: attribute 'NAME'"

  // Throws "FILE: attribute 'NAME' is not EXPECTED (stored as CLASS)" unless accepted.
  void require(bool accepted, const char* expected) const {
    if (!accepted)
      throw InputError(what + " is not " + expected + " (stored as " + class_name(cls) + ")");
  }
  // Reads the value as mem_type into *value (HDF5 converts between numeric types).
  void read(hid_t mem_type, void* value) const {
    if (H5Aread(attribute.get(), mem_type, value) < 0) throw InputError(what + " cannot be read");
  }
};

OpenAttribute open_attribute(hid_t file, const std::string& file_name, const std::string& name) {
  std::string what = file_name + ": " + attribute_label(name);
  if (H5Aexists_by_name(file, "/", name.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(file_name + ": missing " + attribute_label(name));
  Handle attribute(H5Aopen_by_name(file, "/", name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attribute.valid()) throw InputError(what + " cannot be opened");
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  const hssize_t values = H5Sget_simple_extent_npoints(space.get());
  if (values != 1)
    throw InputError(what + " holds " + std::to_string(values) + " values, expected one");
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  return {std::move(attribute), std::move(type), cls, std::move(what)};
}

// Replaces any attribute of the same name, so a writer can update a value (e.g. "seconds").
void write_attribute(hid_t file, const std::string& file_name, const std::string& name,
                     hid_t file_type, hid_t mem_type, const void* value) {
  if (H5Aexists_by_name(file, "/", name.c_str(), H5P_DEFAULT) > 0)
    H5Adelete_by_name(file, "/", name.c_str(), H5P_DEFAULT);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate_by_name(file, "/", name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), mem_type, value) < 0 || attribute.close() < 0)
    throw EnvironmentError(file_name + ": " + attribute_label(name) + " cannot be written" + hdf5_reason());
}

}  // namespace

// --- opening and closing ---------------------------------------------------------------------------

void prepare_hdf5() {
  static const bool prepared = [] {
    // No exit handler: after a close that failed (a full disk), HDF5's own handler closes the broken
    // file again at exit and crashes (H5F__close_cb from H5_term_library). Every file we write is
    // closed by its owner; the OS releases the rest. Must precede the library's first use.
    H5dont_atexit();
    // HDF5 prints its whole error stack to stderr by default; we report every failure ourselves in
    // one line.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)prepared;
}

H5File::H5File(long long id, std::filesystem::path path) : id_(id), path_(std::move(path)) {}

H5File H5File::open_read(const std::filesystem::path& path) {
  prepare_hdf5();
  // HDF5 says only "unable to open file"; tell the user which of the usual reasons it is.
  const std::string failed = path.string() + ": cannot open as HDF5";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(failed + " (no such file)");
  if (std::filesystem::is_directory(path, ec)) throw InputError(failed + " (it is a folder)");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    if (!std::ifstream(path).is_open()) throw InputError(failed + " (not readable)");
    if (!has_hdf5_signature(path)) throw InputError(failed + " (not an HDF5 file)");
    // E.g. a truncated file, or a file system without the locks HDF5 1.10+ takes by default.
    throw InputError(failed + " (damaged, or locking failed: try HDF5_USE_FILE_LOCKING=FALSE)");
  }
  return H5File(id, path);
}

H5File H5File::create(const std::filesystem::path& path) {
  prepare_hdf5();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw_create_failure(final_name_of(path).string() + ": cannot create HDF5 file");
  return H5File(id, path);
}

H5File H5File::open_image(std::span<const unsigned char> image, const std::string& name) {
  prepare_hdf5();
  const std::string failed = name + ": cannot open as HDF5";
  if (image.empty()) throw InputError(failed + " (empty image)");
  // The core driver serves the file from memory; HDF5 copies the image, so IMAGE may go afterwards.
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (H5Pset_fapl_core(access.get(), 1 << 16, 0) < 0 ||
      H5Pset_file_image(access.get(), const_cast<unsigned char*>(image.data()), image.size()) < 0)
    throw std::runtime_error(failed + " (file image refused)");
  const hid_t id = H5Fopen(name.c_str(), H5F_ACC_RDONLY, access.get());
  if (id < 0) throw InputError(failed + " (not an HDF5 file, or damaged)");
  return H5File(id, name);
}

H5File::H5File(H5File&& other) noexcept
    : id_(std::exchange(other.id_, -1)), path_(std::move(other.path_)) {}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) H5Fclose(id_);
    id_ = std::exchange(other.id_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

// Quiet: a destructor cannot report; callers who need to know that the data reached the file call
// close(). One try only: the id is HDF5's no more, whatever the result.
H5File::~H5File() {
  if (id_ >= 0) H5Fclose(id_);
}

void H5File::close() {
  require_open();
  // The id is given up before the call: after a failed close nothing may call HDF5 on the file again.
  if (H5Fclose(std::exchange(id_, -1)) < 0)
    throw EnvironmentError(final_name_of(path_).string() + ": cannot close HDF5 file, data not written" + hdf5_reason());
}

void H5File::require_open() const {
  if (id_ < 0) throw std::logic_error("H5File '" + path_.string() + "' used after close() or a move");
}

// --- datasets --------------------------------------------------------------------------------------

bool H5File::has_dataset(const std::string& name) const {
  require_open();
  if (H5Lexists(id_, name.c_str(), H5P_DEFAULT) <= 0) return false;
  const Handle object(H5Oopen(id_, name.c_str(), H5P_DEFAULT), H5Oclose);
  return object.valid() && H5Iget_type(object.get()) == H5I_DATASET;
}

std::vector<std::size_t> H5File::shape(const std::string& name) const {
  require_open();
  return open_dataset(id_, path_.string(), name).shape;
}

std::vector<double> H5File::read_1d(const std::string& name) const {
  require_open();
  std::vector<std::size_t> shape;
  return read_float64(id_, path_.string(), name, 1, &shape);
}

Array2D H5File::read_2d(const std::string& name) const {
  require_open();
  std::vector<std::size_t> shape;
  Array2D array;
  array.data = read_float64(id_, path_.string(), name, 2, &shape);
  array.rows = shape[0];
  array.cols = shape[1];
  return array;
}

Array2D H5File::read_rows(const std::string& name, std::size_t row0, std::size_t rows) const {
  require_open();
  std::vector<std::size_t> shape;
  const std::pair<std::size_t, std::size_t> range{row0, rows};
  Array2D array;
  array.data = read_float64(id_, path_.string(), name, 2, &shape, &range);
  array.rows = rows;
  array.cols = shape[1];
  return array;
}

void H5File::write(const std::string& name, std::span<const double> data,
                   std::vector<std::size_t> shape) {
  require_open();
  write_dataset(id_, final_name_of(path_).string(), name, data, shape);
}

void H5File::write(const std::string& name, std::span<const std::int64_t> data,
                   std::vector<std::size_t> shape) {
  require_open();
  write_dataset(id_, final_name_of(path_).string(), name, data, shape);
}

// --- root attributes -------------------------------------------------------------------------------

bool H5File::has_attribute(const std::string& name) const {
  require_open();
  return H5Aexists_by_name(id_, "/", name.c_str(), H5P_DEFAULT) > 0;
}

double H5File::read_double(const std::string& name) const {
  require_open();
  const OpenAttribute a = open_attribute(id_, path_.string(), name);
  a.require(is_numeric(a.cls), "a number");
  double value = 0;
  a.read(H5T_NATIVE_DOUBLE, &value);
  return value;
}

std::int64_t H5File::read_int(const std::string& name) const {
  require_open();
  const OpenAttribute a = open_attribute(id_, path_.string(), name);
  // A float is refused rather than truncated: a count stored as 2.5 is a malformed file.
  a.require(a.cls == H5T_INTEGER, "an integer");
  std::int64_t value = 0;
  a.read(H5T_NATIVE_INT64, &value);
  return value;
}

std::string H5File::read_string(const std::string& name) const {
  require_open();
  const OpenAttribute a = open_attribute(id_, path_.string(), name);
  a.require(a.cls == H5T_STRING, "a string");

  if (H5Tis_variable_str(a.type.get()) > 0) {
    // Variable-length (h5py's default for str): HDF5 allocates the characters, we free them.
    const Handle mem_type = variable_string_type(H5Tget_cset(a.type.get()));
    char* text = nullptr;
    a.read(mem_type.get(), &text);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  // Fixed-length (h5py's numpy.bytes_, Fortran and IDL writers): null-terminated, null- or
  // space-padded within the stored size.
  const std::size_t size = H5Tget_size(a.type.get());
  std::string value(size, '\0');
  if (size > 0) a.read(a.type.get(), value.data());
  value.resize(std::min(value.find('\0'), size));
  if (H5Tget_strpad(a.type.get()) == H5T_STR_SPACEPAD) value.erase(value.find_last_not_of(' ') + 1);
  return value;
}

void H5File::attribute(const std::string& name, double value) {
  require_open();
  write_attribute(id_, final_name_of(path_).string(), name, H5Types<double>::file(), H5Types<double>::memory(),
                  &value);
}

void H5File::attribute(const std::string& name, std::int64_t value) {
  require_open();
  write_attribute(id_, final_name_of(path_).string(), name, H5Types<std::int64_t>::file(),
                  H5Types<std::int64_t>::memory(), &value);
}

void H5File::attribute(const std::string& name, const std::string& value) {
  require_open();
  const Handle type = variable_string_type();
  const char* text = value.c_str();  // a variable-length string is passed as its char* pointer
  write_attribute(id_, final_name_of(path_).string(), name, type.get(), type.get(), &text);
}

}  // namespace diskgrav
