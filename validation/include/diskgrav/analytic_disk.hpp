// Thin disks with exact in-plane potential and acceleration (G = 1), the references of the accuracy
// harness and the tests. Every disk gives point values and cell averages of sigma (DensityField).
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "diskgrav/density_field.hpp"
#include "diskgrav/grid.hpp"

namespace diskgrav {

class AnalyticDisk : public DensityField {
 public:
  // Stable name, e.g. "gaussian"; the one make_disk() takes.
  virtual std::string name() const = 0;
  // False for density-only profiles (the paper's initial disk): phi()/accel() then throw.
  virtual bool has_potential() const { return true; }
  // Exact in-plane potential Phi(x, y) of the whole (untruncated) disk.
  virtual double phi(double x, double y) const = 0;
  // Exact in-plane acceleration g = -grad Phi.
  virtual Vec2 accel(double x, double y) const = 0;
  // Exact potential off the plane, Phi(x, y, z); throws std::logic_error where not available.
  virtual double phi3d(double x, double y, double z) const;
  // Total mass of the untruncated disk.
  virtual double mass() const = 0;
  // Radius about the disk's centre beyond which sigma is exactly zero (infinity for infinite disks).
  virtual double support_radius() const = 0;
  // Half-width of the centred square the accuracy harness covers with its grid.
  virtual double extent() const = 0;
  // Fraction of the mass outside the square [-extent, extent]^2 (0 for a compact disk inside it).
  virtual double mass_outside_extent() const = 0;
  // Whether sigma is infinitely differentiable (what the orders of convergence depend on).
  virtual bool smooth() const = 0;
  // One line for tables and docs: profile, parameters, smoothness.
  virtual std::string description() const = 0;

  // Default cell and sector averages by adaptive cubature that subdivides cells cut by a
  // discontinuity of sigma or its derivatives (disk rims), to about 1e-12 relative.
  double cell_average(double xa, double xb, double ya, double yb) const override;
  double sector_average(double ra, double rb, double pa, double pb) const override;
};

// The named disks with their canonical parameters (documented in docs/analytic-disks.md):
// maclaurin, maclaurin32, uniform, gaussian, exponential, kuzmin, clumps, paper-disk.
std::vector<std::string> disk_names();
// Throws InputError naming the unknown disk and listing the known ones.
std::unique_ptr<AnalyticDisk> make_disk(std::string_view name);

// `base` turned counter-clockwise by `rotation` radians about the origin, exactly: sigma, Phi (also off
// the plane) and g of the base at the turned-back point, g turned forward. Sector averages are the
// base's over the shifted angles (exact); rectangle averages by the default adaptive cubature (the
// base's own when rotation is 0). Name, mass, support radius, extent and smoothness are the base's; so
// is mass_outside_extent(), exact for an axisymmetric base and otherwise the unturned disk's. `base`
// must outlive the result.
std::unique_ptr<AnalyticDisk> rotated_disk(const AnalyticDisk& base, double rotation);

}  // namespace diskgrav
