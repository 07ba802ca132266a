// Tests of the catalogue of named disks: canonical parameters and the error for an unknown name.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analytic_test_support.hpp"
#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {
namespace {

using namespace test;

TEST(DiskCatalogue, EveryNameBuildsWithItsCanonicalParameters) {
  const std::vector<std::string> names = disk_names();
  EXPECT_EQ(names.size(), 8u);
  for (const std::string& n : names) {
    const auto d = make_disk(n);
    EXPECT_EQ(d->name(), n);
    EXPECT_FALSE(d->description().empty());
    EXPECT_GT(d->mass(), 0);
  }
  EXPECT_EQ(make_disk("gaussian")->extent(), 1.2);
  EXPECT_EQ(make_disk("paper-disk")->extent(), 2.5);
  EXPECT_EQ(make_disk("kuzmin")->extent(), 1.25);
  EXPECT_EQ(make_disk("gaussian")->description(), "gaussian s=0.15 sigma0=1 (smooth)");
  for (const std::string n : {"gaussian", "kuzmin"}) EXPECT_TRUE(make_disk(n)->smooth()) << n;
  for (const std::string n : {"maclaurin", "maclaurin32", "uniform", "exponential", "clumps", "paper-disk"})
    EXPECT_FALSE(make_disk(n)->smooth()) << n;
  EXPECT_EQ(make_disk("maclaurin")->support_radius(), 1);
  EXPECT_EQ(make_disk("paper-disk")->support_radius(), 2);
  EXPECT_EQ(make_disk("kuzmin")->support_radius(), kInf);
  EXPECT_EQ(make_disk("clumps")->support_radius(), kInf);  // Gaussian clumps reach everywhere
  EXPECT_NEAR(make_disk("maclaurin")->mass(), 2 * kPi / 3, 1e-15);
  double clumps = 2 * kPi / 5;
  for (const Clump& c : kClumps) clumps += 2 * kPi * c.s * c.s * c.sigma0;
  EXPECT_NEAR(make_disk("clumps")->mass(), clumps, 1e-14);
  EXPECT_NEAR(make_disk("clumps")->sigma(0.45, 0.2), std::pow(1 - 0.45 * 0.45 - 0.04, 1.5) + 3 +
                                                         2 * std::exp(-(0.75 * 0.75 + 0.09) / (2 * 0.0064)) +
                                                         4 * std::exp(-(0.35 * 0.35 + 0.64) / (2 * 0.0016)),
              1e-14);
}

TEST(DiskCatalogue, UnknownNameThrowsInputErrorListingTheKnownNames) {
  try {
    (void)make_disk("maclaurin64");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("maclaurin64"), std::string::npos) << what;
    for (const std::string& n : disk_names()) EXPECT_NE(what.find(n), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace diskgrav
