// A thin RAII layer over the HDF5 C library: files, 1D/2D float64 datasets and scalar attributes,
// with errors that name the file and the missing or malformed object (InputError).
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace diskgrav {

struct Array2D {
  std::size_t rows = 0, cols = 0;  // HDF5 shape [rows][cols], row-major
  std::vector<double> data;
};

// Sets HDF5 up before its first use (no exit handler, no printed error stacks); every entry point
// calls it, and it runs at program load. Idempotent.
void prepare_hdf5();

class H5File {
 public:
  // Opens an existing file read-only. Throws InputError "PATH: cannot open as HDF5" if missing.
  static H5File open_read(const std::filesystem::path& path);
  // Creates (truncates) a file for writing. A missing or unwritable folder is an InputError; a full
  // disk or an I/O error an EnvironmentError with the system's reason.
  static H5File create(const std::filesystem::path& path);
  // Opens an HDF5 file image held in memory, read-only (the fuzz target's way in); NAME labels errors.
  static H5File open_image(std::span<const unsigned char> image, const std::string& name);

  H5File(H5File&&) noexcept;
  H5File& operator=(H5File&&) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  const std::filesystem::path& path() const { return path_; }

  bool has_dataset(const std::string& name) const;
  // Dimensions of a dataset, without reading it (e.g. to refuse a grid too large for memory first);
  // throws InputError on a missing dataset.
  std::vector<std::size_t> shape(const std::string& name) const;
  // float64 dataset of rank 1 / rank 2; throws InputError on missing dataset or wrong rank.
  std::vector<double> read_1d(const std::string& name) const;
  Array2D read_2d(const std::string& name) const;
  // Only the rows [row0, row0 + rows) of a rank-2 dataset (what one rank of a slab decomposition
  // loads); InputError as read_2d, and for rows outside the dataset.
  Array2D read_rows(const std::string& name, std::size_t row0, std::size_t rows) const;
  // Writes a new dataset; checks the free space for it first, and its write and close after (a full
  // disk is an EnvironmentError with the system's reason).
  void write(const std::string& name, std::span<const double> data, std::vector<std::size_t> shape);
  void write(const std::string& name, std::span<const std::int64_t> data, std::vector<std::size_t> shape);

  // Root attributes. read_* throw InputError on a missing attribute or a wrong type.
  bool has_attribute(const std::string& name) const;
  double read_double(const std::string& name) const;
  std::int64_t read_int(const std::string& name) const;
  std::string read_string(const std::string& name) const;
  void attribute(const std::string& name, double value);
  void attribute(const std::string& name, std::int64_t value);
  void attribute(const std::string& name, int value) { attribute(name, std::int64_t{value}); }
  void attribute(const std::string& name, const std::string& value);
  // Closes the file, flushing it; further use throws. A failed close (EnvironmentError) releases the
  // file too: nothing calls HDF5 on it again.
  void close();

 private:
  H5File(long long id, std::filesystem::path path);
  void require_open() const;  // throws std::logic_error after close() or a move
  long long id_ = -1;  // hid_t
  std::filesystem::path path_;
};

}  // namespace diskgrav
