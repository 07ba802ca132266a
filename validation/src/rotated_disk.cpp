// A disk turned rigidly about the origin (rotated_disk in analytic_disk.hpp).
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/error.hpp"

namespace diskgrav {
namespace {

class RotatedDisk final : public AnalyticDisk {
 public:
  RotatedDisk(const AnalyticDisk& base, double rotation)
      : base_(base), rot_(rotation), c_(std::cos(rotation)), s_(std::sin(rotation)) {}

  std::string name() const override { return base_.name(); }
  bool has_potential() const override { return base_.has_potential(); }
  double sigma(double x, double y) const override { return base_.sigma(back_x(x, y), back_y(x, y)); }
  double phi(double x, double y) const override { return base_.phi(back_x(x, y), back_y(x, y)); }
  Vec2 accel(double x, double y) const override {
    const Vec2 b = base_.accel(back_x(x, y), back_y(x, y));
    return {c_ * b.x - s_ * b.y, s_ * b.x + c_ * b.y};
  }
  double phi3d(double x, double y, double z) const override { return base_.phi3d(back_x(x, y), back_y(x, y), z); }
  double mass() const override { return base_.mass(); }
  double support_radius() const override { return base_.support_radius(); }
  double extent() const override { return base_.extent(); }
  double mass_outside_extent() const override { return base_.mass_outside_extent(); }
  bool smooth() const override { return base_.smooth(); }
  std::string description() const override {
    std::ostringstream d;
    d << base_.description();
    if (rot_ != 0) d << ", turned by " << rot_ << " rad";
    return d.str();
  }
  double cell_average(double xa, double xb, double ya, double yb) const override {
    return rot_ == 0 ? base_.cell_average(xa, xb, ya, yb) : AnalyticDisk::cell_average(xa, xb, ya, yb);
  }
  double sector_average(double ra, double rb, double pa, double pb) const override {
    return base_.sector_average(ra, rb, pa - rot_, pb - rot_);
  }

 private:
  double back_x(double x, double y) const { return c_ * x + s_ * y; }
  double back_y(double x, double y) const { return -s_ * x + c_ * y; }

  const AnalyticDisk& base_;
  double rot_, c_, s_;
};

}  // namespace

std::unique_ptr<AnalyticDisk> rotated_disk(const AnalyticDisk& base, double rotation) {
  if (!std::isfinite(rotation)) throw InputError("rotation must be finite");
  return std::make_unique<RotatedDisk>(base, rotation);
}

}  // namespace diskgrav
