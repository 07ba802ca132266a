// libFuzzer target: the density reader (docs/reliability.md "Fuzzing"). Each input is an HDF5 file image,
// mutated from the well-formed seeds in io/fuzz/corpus/density/ (make_corpus.py); it is opened from
// memory and read the way `diskgrav potential` reads its input: the grid attribute, /sigma's shape, the
// grid's attributes, then /sigma itself (whole and by rows) and /points. A malformed file must end in
// an InputError, one line; anything else (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "diskgrav/error.hpp"
#include "diskgrav/h5_file.hpp"

namespace {

// What potential checks before reading: a rank-2 /sigma of 3 .. 2^30 cells a side (its memory check
// then bounds the rest; here a smaller cap keeps each run fast).
bool readable_shape(const std::vector<std::size_t>& shape) {
  return shape.size() == 2 && shape[0] >= 3 && shape[1] >= 3 && shape[0] <= (1u << 12) && shape[1] <= (1u << 12);
}

void read_density(const diskgrav::H5File& f) {
  const std::string grid = f.read_string("grid");
  const std::vector<std::size_t> shape = f.shape("/sigma");
  for (const char* name : {"x0", "y0", "hx", "hy", "hr"})
    if (f.has_attribute(name)) (void)f.read_double(name);
  if (f.has_attribute("nr")) (void)f.read_int("nr");
  if (readable_shape(shape)) {
    const diskgrav::Array2D all = f.read_2d("/sigma");
    const diskgrav::Array2D rows = f.read_rows("/sigma", shape[0] / 2, shape[0] - shape[0] / 2);
    if (all.data.size() != shape[0] * shape[1] || rows.data.size() != (shape[0] - shape[0] / 2) * shape[1])
      __builtin_trap();  // the reader returned another shape than it reported
  }
  if (f.has_dataset("/points")) (void)f.read_2d("/points");
  if (f.has_dataset("/line")) (void)f.read_1d("/line");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const diskgrav::H5File f = diskgrav::H5File::open_image(std::span<const unsigned char>(data, size), "fuzz.h5");
    read_density(f);
  } catch (const diskgrav::InputError&) {
    // refused with one line: the expected outcome for a malformed file
  }
  return 0;
}
