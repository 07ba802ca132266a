// Tests of the file layer: HDF5 round trips and read errors, provenance (atomic output:
// test_atomic_output.cpp). Each test works in its own fresh temporary folder, removed afterwards.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <regex>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "diskgrav/error.hpp"
#include "diskgrav/h5_file.hpp"
#include "diskgrav/provenance.hpp"
#include "io_test_support.hpp"

using diskgrav::H5File;
using diskgrav::InputError;

namespace {

// ---- HDF5 round trips -----------------------------------------------------------------------------

using H5RoundTrip = IoTest;

TEST_F(H5RoundTrip, Float64DatasetsOneAndTwoDimensionalExact) {
  const std::vector<double> line = {0.1, -0.0, std::numbers::pi, 1e-300,
                                    std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::lowest()};
  std::vector<double> plane(3 * 4);
  for (std::size_t k = 0; k < plane.size(); ++k) plane[k] = 1.0 / (k + 3.0) - 0.25 * k;
  {
    H5File file = H5File::create(at("a.h5"));
    file.write("/x", line, {line.size()});
    file.write("/sigma", plane, {3, 4});  // [rows][cols]
    file.write("/empty", std::vector<double>{}, {0});
    file.close();
  }
  const H5File file = H5File::open_read(at("a.h5"));
  EXPECT_TRUE(file.has_dataset("/sigma"));
  EXPECT_TRUE(file.has_dataset("x"));  // the leading slash is optional
  EXPECT_FALSE(file.has_dataset("/phi"));
  EXPECT_FALSE(file.has_dataset("/no/such/group"));

  EXPECT_EQ(file.shape("/sigma"), (std::vector<std::size_t>{3, 4}));
  EXPECT_EQ(file.shape("x"), (std::vector<std::size_t>{line.size()}));
  EXPECT_EQ(file.shape("/empty"), (std::vector<std::size_t>{0}));

  const std::vector<double> line_back = file.read_1d("/x");
  EXPECT_EQ(line_back, line);
  EXPECT_TRUE(std::signbit(line_back[1])) << "-0.0 must keep its sign";
  const diskgrav::Array2D plane_back = file.read_2d("/sigma");
  EXPECT_EQ(plane_back.rows, 3u);
  EXPECT_EQ(plane_back.cols, 4u);
  EXPECT_EQ(plane_back.data, plane);
  EXPECT_TRUE(file.read_1d("/empty").empty());
}

TEST_F(H5RoundTrip, Int64DatasetReadsAsFloat64) {
  const std::vector<std::int64_t> counts = {0, -7, 42, std::int64_t{1} << 53};
  {
    H5File file = H5File::create(at("a.h5"));
    file.write("/counts", counts, {2, 2});
  }
  const diskgrav::Array2D back = H5File::open_read(at("a.h5")).read_2d("/counts");
  EXPECT_EQ(back.data, (std::vector<double>{0.0, -7.0, 42.0, 9007199254740992.0}));
}

TEST_F(H5RoundTrip, AttributesOfEveryTypeExact) {
  {
    H5File file = H5File::create(at("a.h5"));
    file.attribute("hx", 0.1);
    file.attribute("pi", std::numbers::pi);
    file.attribute("big", std::numeric_limits<std::int64_t>::max());
    file.attribute("small", std::numeric_limits<std::int64_t>::min());
    file.attribute("iterations", 12);  // int overload
    file.attribute("grid", std::string("cartesian"));
    file.attribute("utf8", std::string("\xcf\x83 \xe2\x89\x88 2\xcf\x80"));  // "σ ≈ 2π"
    file.attribute("empty", std::string());
    file.attribute("seconds", 1.0);
    file.attribute("seconds", 2.5);  // rewriting replaces
  }
  const H5File file = H5File::open_read(at("a.h5"));
  EXPECT_TRUE(file.has_attribute("hx"));
  EXPECT_FALSE(file.has_attribute("hy"));
  EXPECT_EQ(file.read_double("hx"), 0.1);
  EXPECT_EQ(file.read_double("pi"), std::numbers::pi);
  EXPECT_EQ(file.read_int("big"), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(file.read_int("small"), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(file.read_int("iterations"), 12);
  EXPECT_EQ(file.read_double("iterations"), 12.0);  // an integer is a number
  EXPECT_EQ(file.read_string("grid"), "cartesian");
  EXPECT_EQ(file.read_string("utf8"), "\xcf\x83 \xe2\x89\x88 2\xcf\x80");
  EXPECT_EQ(file.read_string("empty"), "");
  EXPECT_EQ(file.read_double("seconds"), 2.5);
}

TEST_F(H5RoundTrip, MoveTransfersTheOpenFile) {
  H5File a = H5File::create(at("a.h5"));
  a.attribute("first", 1.0);
  H5File b = std::move(a);
  b.attribute("second", 2.0);
  EXPECT_THROW(a.has_attribute("first"), std::logic_error);  // NOLINT(bugprone-use-after-move)

  H5File c = H5File::create(at("c.h5"));
  c = std::move(b);  // closes c.h5, takes over a.h5
  EXPECT_EQ(c.path(), at("a.h5"));
  c.attribute("third", 3.0);
  c.close();
  EXPECT_THROW(c.read_double("third"), std::logic_error);
  EXPECT_THROW(c.close(), std::logic_error);

  const H5File back = H5File::open_read(at("a.h5"));
  EXPECT_EQ(back.read_double("first") + back.read_double("second") + back.read_double("third"), 6.0);
  EXPECT_NO_THROW(H5File::open_read(at("c.h5")));
}

TEST_F(H5RoundTrip, WriteRefusesAShapeTheDataDoesNotFill) {
  H5File file = H5File::create(at("a.h5"));
  const std::vector<double> six(6, 1.0);
  expect_error<std::invalid_argument>([&] { file.write("/a", six, {2, 4}); }, "'/a'");
  expect_error<std::invalid_argument>([&] { file.write("/b", six, {}); }, "'/b'");
  const std::vector<std::int64_t> three(3, 1);
  expect_error<std::invalid_argument>([&] { file.write("/c", three, {4}); }, "'/c'");
  file.write("/d", six, {6});
  expect_error<std::invalid_argument>([&] { file.write("/d", six, {6}); }, "already exists");
  EXPECT_FALSE(file.has_dataset("/a"));
}

// ---- HDF5 read errors: one line naming the file and the object ----------------------------------

using H5Errors = IoTest;

TEST_F(H5Errors, MissingFile) {
  const fs::path path = at("in.h5");
  expect_error<InputError>([&] { H5File::open_read(path); },
                           path.string() + ": cannot open as HDF5 (no such file)");
}

TEST_F(H5Errors, NotAnHdf5FileOrAFolder) {
  write_text(at("in.h5"), "sigma = 1\n");
  expect_error<InputError>([&] { H5File::open_read(at("in.h5")); },
                           at("in.h5").string() + ": cannot open as HDF5 (not an HDF5 file)");
  expect_error<InputError>([&] { H5File::open_read(dir_); }, "(it is a folder)");

  { H5File::create(at("whole.h5")).write("/x", std::vector<double>(1000, 1.0), {1000}); }
  const std::string whole = read_text(at("whole.h5"));
  write_text(at("truncated.h5"), whole.substr(0, whole.size() / 2));
  expect_error<InputError>([&] { H5File::open_read(at("truncated.h5")); },
                           at("truncated.h5").string() + ": cannot open as HDF5 (damaged");
}

TEST_F(H5Errors, CreateInMissingFolder) {
  expect_error<InputError>([&] { H5File::create(at("no/out.h5")); }, "cannot create HDF5 file");
}

TEST_F(H5Errors, MissingDatasetAndWrongRank) {
  {
    H5File file = H5File::create(at("in.h5"));
    file.write("/x", std::vector<double>{1, 2}, {2});
    file.write("/sigma2", std::vector<double>{1, 2, 3, 4}, {2, 2});
    file.attribute("grid", std::string("cartesian"));
  }
  const H5File file = H5File::open_read(at("in.h5"));
  const std::string name = at("in.h5").string();
  expect_error<InputError>([&] { file.read_2d("/sigma"); }, name + ": missing dataset '/sigma'");
  expect_error<InputError>([&] { file.read_1d("sigma"); }, name + ": missing dataset '/sigma'");
  expect_error<InputError>([&] { file.shape("/sigma"); }, name + ": missing dataset '/sigma'");
  expect_error<InputError>([&] { file.read_2d("/x"); },
                           name + ": dataset '/x' has rank 1, expected 2");
  expect_error<InputError>([&] { file.read_1d("/sigma2"); },
                           name + ": dataset '/sigma2' has rank 2, expected 1");
}

TEST_F(H5Errors, MissingAttributeAndWrongType) {
  {
    H5File file = H5File::create(at("in.h5"));
    file.attribute("hx", std::string("0.1"));
    file.attribute("seconds", 0.5);
  }
  const H5File file = H5File::open_read(at("in.h5"));
  const std::string name = at("in.h5").string();
  expect_error<InputError>([&] { file.read_double("hy"); }, name + ": missing attribute 'hy'");
  expect_error<InputError>([&] { file.read_string("grid"); }, name + ": missing attribute 'grid'");
  expect_error<InputError>([&] { file.read_double("hx"); },
                           name + ": attribute 'hx' is not a number (stored as string)");
  expect_error<InputError>([&] { file.read_int("seconds"); },
                           name + ": attribute 'seconds' is not an integer (stored as float)");
  expect_error<InputError>([&] { file.read_string("seconds"); },
                           name + ": attribute 'seconds' is not a string (stored as float)");
}

TEST_F(H5Errors, HdfLibraryPrintsNothing) {
  write_text(at("text.h5"), "not hdf5");
  { H5File::create(at("in.h5")); }
  ::testing::internal::CaptureStderr();
  EXPECT_THROW(H5File::open_read(at("text.h5")), InputError);
  const H5File file = H5File::open_read(at("in.h5"));
  EXPECT_THROW(file.read_1d("/sigma"), InputError);
  EXPECT_THROW(file.read_double("hx"), InputError);
  EXPECT_FALSE(file.has_dataset("/a/b"));
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// ---- interplay with h5py, the tool users write inputs and read outputs with ------------------------

// Runs a Python script with Debian's interpreter (docs/design.md: /usr/bin/python3 has numpy and h5py);
// returns false, so the caller skips, where that interpreter or h5py is missing.
bool h5py_available() {
  static const bool available =
      std::system("/usr/bin/python3 -c 'import h5py, numpy' >/dev/null 2>&1") == 0;
  return available;
}

int run_python(const fs::path& script_path, const std::string& script, const fs::path& h5) {
  write_text(script_path, script);
  const std::string command =
      "/usr/bin/python3 '" + script_path.string() + "' '" + h5.string() + "'";
  return std::system(command.c_str());
}

using H5Interop = IoTest;

TEST_F(H5Interop, ReadsWhatH5pyWrites) {
  if (!h5py_available()) GTEST_SKIP() << "/usr/bin/python3 with h5py and numpy not found";
  ASSERT_EQ(run_python(at("write.py"), R"(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "w") as f:
    f["sigma32"] = np.array([[0.5, 1.25, -3.0], [4.0, 0.0, 2.0**-20]], dtype=np.float32)
    f["counts"] = np.array([1, -2, 3], dtype=np.int32)
    f["names"] = np.array([b"a", b"b"])
    f.attrs["grid"] = "cylindrical"                 # variable-length UTF-8
    f.attrs["fixed"] = np.array(b"fixed", dtype="S16")  # fixed-length, null-padded
    spaced = h5py.h5t.C_S1.copy()                          # fixed-length, space-padded (Fortran)
    spaced.set_size(16)
    spaced.set_strpad(h5py.h5t.STR_SPACEPAD)
    h5py.h5a.create(f.id, b"spaced", spaced, h5py.h5s.create(h5py.h5s.SCALAR)).write(
        np.array(b"blank", dtype="S16"))
    f.attrs["hr"] = 0.02
    f.attrs["hx_int"] = 2                           # an integer where a number is expected
    f.attrs["nr"] = np.int32(64)
    f.attrs["pair"] = [1.0, 2.0]
)", at("in.h5")), 0);
  const H5File file = H5File::open_read(at("in.h5"));
  const diskgrav::Array2D sigma = file.read_2d("sigma32");
  EXPECT_EQ(sigma.rows, 2u);
  EXPECT_EQ(sigma.cols, 3u);
  EXPECT_EQ(sigma.data, (std::vector<double>{0.5, 1.25, -3.0, 4.0, 0.0, std::ldexp(1.0, -20)}));
  EXPECT_EQ(file.read_1d("counts"), (std::vector<double>{1, -2, 3}));
  expect_error<InputError>([&] { file.read_1d("names"); },
                           "dataset '/names' is not numeric (stored as string)");
  EXPECT_EQ(file.read_string("grid"), "cylindrical");
  EXPECT_EQ(file.read_string("fixed"), "fixed");
  EXPECT_EQ(file.read_string("spaced"), "blank");
  EXPECT_EQ(file.read_double("hr"), 0.02);
  EXPECT_EQ(file.read_double("hx_int"), 2.0);
  EXPECT_EQ(file.read_int("nr"), 64);
  expect_error<InputError>([&] { file.read_double("pair"); },
                           "attribute 'pair' holds 2 values, expected one");
}

TEST_F(H5Interop, H5pyReadsWhatWeWrite) {
  if (!h5py_available()) GTEST_SKIP() << "/usr/bin/python3 with h5py and numpy not found";
  {
    H5File file = H5File::create(at("out.h5"));
    file.write("/phi", std::vector<double>{-1.5, -2.5, -3.5, -4.5, -5.5, -6.5}, {2, 3});
    file.write("/steps", std::vector<std::int64_t>{1, 2}, {2});
    file.attribute("solver", std::string("cartesian"));
    file.attribute("seconds", 0.125);
    file.attribute("iterations", 7);
  }
  EXPECT_EQ(run_python(at("check.py"), R"(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    assert f["phi"].dtype == np.float64 and f["phi"].shape == (2, 3), f["phi"]
    assert (f["phi"][...].ravel() == -np.arange(1.5, 7.0)).all(), f["phi"][...]
    assert f["steps"].dtype == np.int64 and list(f["steps"]) == [1, 2]
    assert isinstance(f.attrs["solver"], str) and f.attrs["solver"] == "cartesian", f.attrs["solver"]
    assert f.attrs.get_id("solver").get_type().get_cset() == h5py.h5t.CSET_UTF8
    assert f.attrs["seconds"] == 0.125 and f.attrs["seconds"].dtype == np.float64
    assert f.attrs["iterations"] == 7 and f.attrs["iterations"].dtype == np.int64
)", at("out.h5")), 0);
}

TEST_F(H5Interop, DeclaredShapeTooLargeIsRefusedBeforeReading) {
  if (!h5py_available()) GTEST_SKIP() << "/usr/bin/python3 with h5py and numpy not found";
  // Chunked and never written: a few KiB on disk, whatever the shape (a crafted or damaged file).
  ASSERT_EQ(run_python(at("write.py"), R"(
import sys, h5py
with h5py.File(sys.argv[1], "w") as f:
    f.create_dataset("wraps", shape=(2**33, 2**33), dtype="f8", chunks=(1, 1))
    f.create_dataset("huge", shape=(2**50,), dtype="f8", chunks=(1,))
)", at("in.h5")), 0);
  const H5File file = H5File::open_read(at("in.h5"));
  expect_error<InputError>([&] { file.read_2d("wraps"); }, "declares more values than any machine holds");
  expect_error<InputError>([&] { file.read_rows("wraps", 0, 2); }, "needs");
  expect_error<InputError>([&] { file.read_1d("huge"); }, "needs");
}

TEST_F(H5RoundTrip, FileImageReadsAsTheFile) {
  {
    H5File file = H5File::create(at("a.h5"));
    file.write("/sigma", std::vector<double>{1, 2, 3, 4, 5, 6}, {2, 3});
    file.attribute("grid", std::string("cartesian"));
    file.close();
  }
  const std::string bytes = read_text(at("a.h5"));
  const H5File image = H5File::open_image(
      std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()), "image.h5");
  EXPECT_EQ(image.read_2d("/sigma").data, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(image.read_string("grid"), "cartesian");
  const std::string garbage = "not an HDF5 file at all";
  expect_error<InputError>([&] {
    H5File::open_image(std::span(reinterpret_cast<const unsigned char*>(garbage.data()), garbage.size()), "g.h5");
  }, "g.h5: cannot open as HDF5");
}

// ---- provenance -----------------------------------------------------------------------------------

const std::vector<std::string> kStringFields = {
    "git_commit", "build_type", "cxx_flags",  "compiler",     "fftw_version",
    "hdf5_version", "cpu_model", "hostname", "timestamp_utc"};
const std::vector<std::string> kIntFields = {"threads", "ranks", "cores"};

TEST(Provenance, JsonHasEveryField) {
  const diskgrav::Provenance p = diskgrav::collect_provenance(3, 2);
  const nlohmann::json j = diskgrav::to_json(p);
  EXPECT_EQ(j.size(), kStringFields.size() + kIntFields.size());
  for (const auto& key : kStringFields) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].is_string()) << key;
  }
  for (const auto& key : kIntFields) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].is_number_integer()) << key;
  }
  EXPECT_FALSE(p.git_commit.empty());
  EXPECT_EQ(j["git_commit"], p.git_commit);
  EXPECT_EQ(j["threads"], 3);
  EXPECT_EQ(j["ranks"], 2);
  EXPECT_GE(p.cores, 1);
  EXPECT_TRUE(p.fftw_version.starts_with("fftw-")) << p.fftw_version;
  EXPECT_TRUE(std::regex_match(p.hdf5_version, std::regex(R"(\d+\.\d+\.\d+)"))) << p.hdf5_version;
  EXPECT_TRUE(std::regex_match(p.timestamp_utc,
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << p.timestamp_utc;
  EXPECT_FALSE(p.cpu_model.empty());
  EXPECT_FALSE(p.hostname.empty());
}

using ProvenanceFile = IoTest;

TEST_F(ProvenanceFile, AttributesRoundTrip) {
  const diskgrav::Provenance p = diskgrav::collect_provenance(4, 8);
  {
    H5File file = H5File::create(at("out.h5"));
    diskgrav::write_attributes(file, p);
  }
  const H5File file = H5File::open_read(at("out.h5"));
  const nlohmann::json j = diskgrav::to_json(p);
  for (const auto& key : kStringFields) EXPECT_EQ(file.read_string(key), j[key]) << key;
  for (const auto& key : kIntFields) EXPECT_EQ(file.read_int(key), j[key]) << key;
  EXPECT_EQ(file.read_int("threads"), 4);
  EXPECT_EQ(file.read_int("ranks"), 8);
}

}  // namespace
