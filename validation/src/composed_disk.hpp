// A disk as a sum of radial profiles, each about its own centre: point values, potential and
// acceleration summed over the components, and exact cell and sector averages (profile_cubature.hpp).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "radial_profile.hpp"

namespace diskgrav::analytic {

struct Component {
  std::unique_ptr<Profile> profile;
  double cx = 0, cy = 0;
};

class ComposedDisk final : public AnalyticDisk {
 public:
  // 1 to 16 components; an empty description is the first component's.
  ComposedDisk(std::string name, double extent, std::vector<Component> parts, std::string description = {});

  std::string name() const override { return name_; }
  bool has_potential() const override;
  double sigma(double x, double y) const override;
  double phi(double x, double y) const override;
  Vec2 accel(double x, double y) const override;
  double phi3d(double x, double y, double z) const override;
  double mass() const override;
  double support_radius() const override;
  double extent() const override { return extent_; }
  double mass_outside_extent() const override;
  bool smooth() const override;
  std::string description() const override { return description_; }

  double cell_average(double xa, double xb, double ya, double yb) const override;
  double sector_average(double ra, double rb, double pa, double pb) const override;

 private:
  void require_potential(const char* what) const;
  double offcentre_sector(const Component& c, double ra, double rb, double pa, double pb, int depth) const;

  std::string name_;
  double extent_;
  std::vector<Component> parts_;
  std::string description_;
};

}  // namespace diskgrav::analytic
