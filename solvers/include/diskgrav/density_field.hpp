// A surface density the solvers can sample on their own cells: point values at cell centres or exact
// cell averages, whichever the solver's kernel is built for (docs/design.md "Grids").
#pragma once

namespace diskgrav {

class DensityField {
 public:
  virtual ~DensityField() = default;
  // sigma at the point (x, y).
  virtual double sigma(double x, double y) const = 0;
  // Mean of sigma over the rectangle [xa, xb] x [ya, yb] (xa < xb, ya < yb), to about 1e-12 relative.
  virtual double cell_average(double xa, double xb, double ya, double yb) const = 0;
  // Area-weighted mean of sigma over the annular sector ra < r < rb, pa < phi < pb (angles in
  // radians, pa < pb, any branch), to about 1e-12 relative.
  virtual double sector_average(double ra, double rb, double pa, double pb) const = 0;
};

}  // namespace diskgrav
