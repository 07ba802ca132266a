// The named disks with their canonical parameters (docs/analytic-disks.md), built from radial profiles.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "composed_disk.hpp"
#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/error.hpp"
#include "radial_profile.hpp"

namespace diskgrav {
namespace {

using analytic::Component;
using analytic::ComposedDisk;
using analytic::kPi;
using analytic::make_exponential;
using analytic::make_gaussian;
using analytic::make_kuzmin;
using analytic::make_maclaurin;
using analytic::make_ring_bump;
using analytic::make_uniform;
using analytic::Profile;

std::vector<Component> single(std::unique_ptr<Profile> p) {
  std::vector<Component> v;
  v.push_back({std::move(p), 0, 0});
  return v;
}

std::unique_ptr<AnalyticDisk> build(std::string_view name) {
  if (name == "maclaurin")
    return std::make_unique<ComposedDisk>("maclaurin", 1.25, single(make_maclaurin(1.0, 1.0, 1)));
  if (name == "maclaurin32")
    return std::make_unique<ComposedDisk>("maclaurin32", 1.25, single(make_maclaurin(1.0, 1.0, 3)));
  if (name == "uniform")
    return std::make_unique<ComposedDisk>("uniform", 1.25, single(make_uniform(1.0, 1.0)));
  if (name == "gaussian")
    return std::make_unique<ComposedDisk>("gaussian", 1.2, single(make_gaussian(1.0, 0.15)));
  if (name == "exponential")
    return std::make_unique<ComposedDisk>("exponential", 1.25, single(make_exponential(1.0, 0.0625)));
  if (name == "kuzmin")
    return std::make_unique<ComposedDisk>("kuzmin", 1.25, single(make_kuzmin(1.0, 0.0625)));
  if (name == "clumps") {
    std::vector<Component> v;
    v.push_back({make_maclaurin(1.0, 1.0, 3), 0, 0});
    struct Clump {
      double x, y, s, sigma0;
    };
    for (const Clump& k : {Clump{0.45, 0.20, 0.05, 3.0}, Clump{-0.30, 0.50, 0.08, 2.0}, Clump{0.10, -0.60, 0.04, 4.0}})
      v.push_back({make_gaussian(k.sigma0, k.s), k.x, k.y});
    return std::make_unique<ComposedDisk>(
        "clumps", 1.25, std::move(v),
        "clumps: maclaurin32 a=1 sigma0=1 + gaussians (x,y,s,sigma0) = (0.45,0.2,0.05,3), (-0.3,0.5,0.08,2), "
        "(0.1,-0.6,0.04,4) (edge at R=1)");
  }
  if (name == "paper-disk") {
    // The paper's initial disk: Maclaurin M = 0.5, R = 2 (sigma0 = 3M / (2 pi R^2)) plus rings.
    constexpr double M = 0.5, R = 2, amp = 0.005, width = 0.1;
    std::vector<Component> v;
    v.push_back({make_maclaurin(3 * M / (2 * kPi * R * R), R, 1), 0, 0});
    for (double rk : {0.8, 1.2, 1.6}) v.push_back({make_ring_bump(amp, rk, width), 0, 0});
    return std::make_unique<ComposedDisk>(
        "paper-disk", 2.5, std::move(v),
        "paper-disk: maclaurin M=0.5 R=2 + cos^2 rings 0.005 wide 0.1 at r=0.8,1.2,1.6 (density only)");
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> disk_names() {
  return {"maclaurin", "maclaurin32", "uniform", "gaussian", "exponential", "kuzmin", "clumps", "paper-disk"};
}

std::unique_ptr<AnalyticDisk> make_disk(std::string_view name) {
  if (auto d = build(name)) return d;
  std::string known;
  for (const std::string& n : disk_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown disk '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace diskgrav
