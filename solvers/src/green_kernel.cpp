// Kernel values of the Cartesian convolution: 1/r with the paper's, the cell-mean or the lattice self
// term, the exact cell mean of 1/r, and the softened kernel; and their force kernels D = -grad K.
#include "diskgrav/green_kernel.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace diskgrav {

namespace {

constexpr std::array<KernelKind, 5> all_kinds{KernelKind::paper, KernelKind::cell_average,
                                              KernelKind::integrated, KernelKind::lattice,
                                              KernelKind::softened};

// Beyond this many cells the closed-form rectangle integral of 1/r loses more digits to cancellation
// (about eps (d/h)^2 ln(d/h)) than the fourth-order far-field series leaves out (about (h/d)^6 / 448).
constexpr double far_field_cells = 48;
// Beyond this many cells the force-kernel cell mean is taken by 4x4 Gauss-Legendre quadrature
// (error about (h / 2d)^8), which there beats the closed form's cancellation.
constexpr double far_force_cells = 32;

// Integral of 1/r over [0, x] x [0, y] for signed x, y (sign(x) sign(y) times the first-quadrant
// integral a asinh(b/a) + b asinh(a/b)).
double corner_integral(double x, double y) {
  double s = 0;
  if (x != 0) s += x * std::asinh(y / std::abs(x));
  if (y != 0) s += y * std::asinh(x / std::abs(y));
  return s;
}

// Integral over y in [y1, y2] of 1/sqrt(x^2 + y^2), x != 0.
double line_integral(double x, double y1, double y2) {
  const double ax = std::abs(x);
  return std::asinh(y2 / ax) - std::asinh(y1 / ax);
}

}  // namespace

std::string_view kernel_name(KernelKind k) {
  switch (k) {
    case KernelKind::paper: return "paper";
    case KernelKind::cell_average: return "cell-average";
    case KernelKind::integrated: return "integrated";
    case KernelKind::lattice: return "lattice";
    case KernelKind::softened: return "softened";
  }
  return "?";
}

std::vector<KernelKind> kernel_kinds() { return {all_kinds.begin(), all_kinds.end()}; }

std::vector<std::string> kernel_names() {
  std::vector<std::string> names;
  for (KernelKind k : all_kinds) names.emplace_back(kernel_name(k));
  return names;
}

Sampling kernel_sampling(KernelKind k) {
  return (k == KernelKind::cell_average || k == KernelKind::integrated) ? Sampling::cell_average
                                                                        : Sampling::point;
}

double lattice_self_term(double hx, double hy) {
  const double h1 = std::min(hx, hy), h2 = std::max(hx, hy);
  const double rho = h2 / h1;
  // sum_{k,n>=1} K0(2 pi k n rho): terms fall like exp(-2 pi k n rho), rho >= 1.
  double sum = 0;
  for (int k = 1;; ++k) {
    const double first = std::cyl_bessel_k(0.0, 2 * std::numbers::pi * k * rho);
    if (first < 1e-18) break;
    for (int n = 1;; ++n) {
      const double term = std::cyl_bessel_k(0.0, 2 * std::numbers::pi * k * n * rho);
      sum += term;
      if (term < 1e-18) break;
    }
  }
  return (2 / h1) * (std::log(4 * std::numbers::pi * h1 / h2) - std::numbers::egamma) - (8 / h1) * sum;
}

double mean_inverse_distance(double dx, double dy, double hx, double hy) {
  const double a = 0.5 * hx, b = 0.5 * hy;
  const double r2 = dx * dx + dy * dy;
  const double hmax = std::max(hx, hy);
  if (r2 < far_field_cells * far_field_cells * hmax * hmax) {
    const double s = corner_integral(dx + a, dy + b) - corner_integral(dx - a, dy + b) -
                     corner_integral(dx + a, dy - b) + corner_integral(dx - a, dy - b);
    return s / (4 * a * b);
  }
  // Mean of f(x + s, y + t) over |s| < a, |t| < b as (1 + a^2/6 d_xx + a^4/120 d_xxxx)(same in y)
  // applied to u = 1/r, with the derivatives of 1/r in closed form.
  const double x2 = dx * dx, y2 = dy * dy;
  const double r = std::sqrt(r2), r5 = r2 * r2 * r, r9 = r5 * r2 * r2;
  const double u = 1 / r;
  const double uxx = (2 * x2 - y2) / r5, uyy = (2 * y2 - x2) / r5;
  const double uxxxx = (24 * x2 * x2 - 72 * x2 * y2 + 9 * y2 * y2) / r9;
  const double uyyyy = (24 * y2 * y2 - 72 * x2 * y2 + 9 * x2 * x2) / r9;
  const double uxxyy = (-12 * x2 * x2 + 81 * x2 * y2 - 12 * y2 * y2) / r9;
  const double hx2 = hx * hx, hy2 = hy * hy;
  return u + (hx2 * uxx + hy2 * uyy) / 24 + (hx2 * hx2 * uxxxx + hy2 * hy2 * uyyyy) / 1920 +
         hx2 * hy2 * uxxyy / 576;
}

Vec2 mean_force_kernel(double dx, double dy, double hx, double hy) {
  const double a = 0.5 * hx, b = 0.5 * hy;
  const double hmax = std::max(hx, hy);
  if (dx * dx + dy * dy >= far_force_cells * far_force_cells * hmax * hmax) {
    // 4-point Gauss-Legendre nodes and weights on [-1, 1].
    static constexpr double node[4] = {-0.8611363115940526, -0.3399810435848563,
                                       0.3399810435848563, 0.8611363115940526};
    static constexpr double weight[4] = {0.3478548451374538, 0.6521451548625461,
                                         0.6521451548625461, 0.3478548451374538};
    Vec2 g;
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q) {
        const double x = dx + a * node[p], y = dy + b * node[q];
        const double r2 = x * x + y * y, w = weight[p] * weight[q] / (r2 * std::sqrt(r2));
        g.x += w * x;
        g.y += w * y;
      }
    return {g.x / 4, g.y / 4};
  }
  // D_x = -d/dx (1/r): its mean over the cell is -(1/4ab) [int_y 1/r]_{x = dx - a}^{dx + a}.
  const double sx = line_integral(dx + a, dy - b, dy + b) - line_integral(dx - a, dy - b, dy + b);
  const double sy = line_integral(dy + b, dx - a, dx + a) - line_integral(dy - b, dx - a, dx + a);
  return {-sx / (4 * a * b), -sy / (4 * a * b)};
}

GreenKernel::GreenKernel(KernelSpec spec, double hx, double hy) : spec_(spec), hx_(hx), hy_(hy) {
  switch (spec.kind) {
    case KernelKind::paper: self_ = 1 / (0.5 * std::min(hx, hy)); break;
    case KernelKind::cell_average:
    case KernelKind::integrated: self_ = mean_inverse_distance(0, 0, hx, hy); break;
    case KernelKind::lattice: self_ = lattice_self_term(hx, hy); break;
    case KernelKind::softened: self_ = 1 / spec.softening; break;
  }
}

double GreenKernel::potential(int i, int j) const {
  const double dx = i * hx_, dy = j * hy_;
  switch (spec_.kind) {
    case KernelKind::integrated: return mean_inverse_distance(dx, dy, hx_, hy_);
    case KernelKind::softened: return 1 / std::sqrt(dx * dx + dy * dy + spec_.softening * spec_.softening);
    default: return (i == 0 && j == 0) ? self_ : 1 / std::sqrt(dx * dx + dy * dy);
  }
}

Vec2 GreenKernel::force(int i, int j) const {
  if (i == 0 && j == 0) return {0, 0};
  const double dx = i * hx_, dy = j * hy_;
  if (spec_.kind == KernelKind::integrated) return mean_force_kernel(dx, dy, hx_, hy_);
  const double eps2 = spec_.kind == KernelKind::softened ? spec_.softening * spec_.softening : 0.0;
  const double r2 = dx * dx + dy * dy + eps2;
  const double inv_r3 = 1 / (r2 * std::sqrt(r2));
  return {dx * inv_r3, dy * inv_r3};
}

}  // namespace diskgrav
