// Grid descriptions shared by every part (docs/design.md "Grids"): cell-centred Cartesian and cylindrical
// planes. Cartesian arrays are row-major with y slow, a[j*nx + i]; cylindrical a[k*nr + i].
#pragma once
#include <cstddef>
#include <numbers>

namespace diskgrav {

struct Vec2 {
  double x = 0, y = 0;
};

struct CartesianGrid {
  int nx = 0, ny = 0;       // cells
  double x0 = 0, y0 = 0;    // lower-left corner of cell (0, 0)
  double hx = 0, hy = 0;    // spacing

  double xc(int i) const { return x0 + (i + 0.5) * hx; }
  double yc(int j) const { return y0 + (j + 0.5) * hy; }
  double cell_area() const { return hx * hy; }
  std::size_t cells() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  double x1() const { return x0 + nx * hx; }
  double y1() const { return y0 + ny * hy; }

  // A square grid of n x n cells covering [-half_width, half_width]^2 (the origin on a cell corner
  // when n is even).
  static CartesianGrid square(int n, double half_width) {
    const double h = 2.0 * half_width / n;
    return {n, n, -half_width, -half_width, h, h};
  }

  // Throws InputError naming the problem: non-positive or non-finite spacing, empty grid.
  void validate() const;
};

struct CylindricalGrid {
  int nr = 0, nphi = 0;  // cells in the plane
  double hr = 0;         // radial spacing; r_i = (i + 1/2) hr

  double rc(int i) const { return (i + 0.5) * hr; }
  double hphi() const { return 2.0 * std::numbers::pi / nphi; }
  double phic(int k) const { return (k + 0.5) * hphi(); }
  double radius() const { return nr * hr; }
  std::size_t cells() const { return static_cast<std::size_t>(nr) * static_cast<std::size_t>(nphi); }
  // Area of ring i's cell: (r_{i+1/2}^2 - r_{i-1/2}^2) hphi / 2 = r_i hr hphi.
  double cell_area(int i) const { return rc(i) * hr * hphi(); }

  void validate() const;
};

}  // namespace diskgrav
