// Far-field boundary values of the cylindrical solver: the multipole expansion of a thin disk's mass
// about its centre of mass, evaluated on the cylinder's side (r = R) and top (z = zmax). Order 2
// (monopole + quadrupole) is MacCullagh's formula of docs/method.md §2.1; higher orders push the boundary
// error below the discretisation error.
#pragma once
#include <span>
#include <vector>

#include "diskgrav/grid.hpp"

namespace diskgrav {

// The 3D domain of the cylindrical solver: the plane grid and nz cells of height hz above it,
// centred at z_j = (j + 1/2) hz, so the disk plane is the bottom face (docs/design.md "Grids").
struct CylinderDomain {
  CylindricalGrid plane;
  int nz = 0;
  double hz = 0;

  double zc(int j) const { return (j + 0.5) * hz; }
  double zmax() const { return nz * hz; }
};

// Calls value(r, phi, z) at every Dirichlet point of the cylinder, in the layouts the solver
// transforms along phi: side[k*nz + j] at (R, phi_k, z_j) on the side face and top[k*nr + i] at
// (r_i, phi_k, zmax) on the top face.
template <class Value>
void fill_boundary(const CylinderDomain& d, Value&& value, std::span<double> side, std::span<double> top) {
  const CylindricalGrid& g = d.plane;
  for (int k = 0; k < g.nphi; ++k) {
    const double phi = g.phic(k);
    for (int j = 0; j < d.nz; ++j) side[static_cast<std::size_t>(k) * d.nz + j] = value(g.radius(), phi, d.zc(j));
    for (int i = 0; i < g.nr; ++i) top[static_cast<std::size_t>(k) * g.nr + i] = value(g.rc(i), phi, d.zmax());
  }
}

// Phi(x) = -sum_l rho^-(l+1) sum_m eps_m (l-m)!/(l+m)! P_l^m(cos theta) P_l^m(0) Re[e^{i m phi} conj(B_lm)],
// the addition theorem for masses q_n in the plane z = 0 at w_n = x_n + i y_n about the centre of mass,
// with moments B_lm = sum_n q_n |w_n|^(l-m) w_n^m (eps_0 = 1, eps_m = 2; terms with l + m odd vanish in
// the plane). The dipole vanishes about the centre of mass, so order 2 equals MacCullagh's formula
// Phi = -M/rho - (Ix + Iy + Iz - 3 I0) / (2 rho^3). About the axis (the fallback of compute(d, sigma))
// the same series holds with w_n about the axis and keeps the dipole.
class MultipoleExpansion {
 public:
  static constexpr int max_order = 32;

  // Allocates the coefficient tables. Throws InputError for an order outside 0 .. max_order.
  explicit MultipoleExpansion(int order);

  // Moments of the cell masses sigma_c * area_c placed at the cell centres (sigma laid out a[k*nr + i])
  // about their centre of mass. Allocates nothing.
  void compute(const CylindricalGrid& g, std::span<const double> sigma);
  // The same, but about the axis where the sphere about the centre of mass that holds all the mass
  // would reach a point of d's boundary (a disk drifted off the axis; the solver calls this one).
  void compute(const CylinderDomain& d, std::span<const double> sigma);

  // The expansion at the point (x, y, z), in the grid's Cartesian coordinates.
  double potential(double x, double y, double z) const;

  // Fills the side and top values (layouts of fill_boundary). Throws SolveError where the expansion is
  // not valid: mass in the outermost ring (nothing separates it from the side face), or a boundary
  // point not farther from the expansion centre than all the mass. Cells holding less than 1e-15 of the
  // mass, whose potential is below round-off, do not count.
  void evaluate_boundary(const CylinderDomain& d, std::span<double> side, std::span<double> top) const;

  int order() const { return order_; }
  double mass() const { return mass_; }
  // The expansion centre: the centre of mass, or the axis (0, 0).
  Vec2 centre() const { return centre_; }
  // Largest distance from the expansion centre of any point of a cell that holds more than 1e-15 of the mass.
  double mass_radius() const { return mass_radius_; }

 private:
  std::size_t index(int l, int m) const { return static_cast<std::size_t>(l) * (order_ + 1) + m; }
  Vec2 centre_of_mass(const CylindricalGrid& g, std::span<const double> sigma);  // sets mass_
  void accumulate(const CylindricalGrid& g, std::span<const double> sigma, Vec2 centre);
  static double nearest_boundary_point(const CylinderDomain& d, Vec2 c);

  int order_;
  std::vector<double> coeff_;    // eps_m (l-m)!/(l+m)! P_l^m(0), zero for l + m odd
  std::vector<double> re_, im_;  // B_lm
  double mass_ = 0;
  Vec2 centre_;
  double mass_radius_ = 0;
  bool outer_ring_mass_ = false;
};

}  // namespace diskgrav
