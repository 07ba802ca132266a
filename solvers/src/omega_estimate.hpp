// The over-relaxation of each harmonic's block SOR from Young's theory, with the line-Jacobi spectral
// radius computed exactly (docs/method.md §2.1, docs/cylindrical-solver.md), and the relative cost of a
// harmonic's SOR solve that follows from it.
#pragma once
#include <span>

#include "harmonic_lines.hpp"

namespace diskgrav {

struct OmegaEstimate {
  double rho_jacobi = 0;     // spectral radius of the line-Jacobi iteration
  double optimal_omega = 1;  // 2 / (1 + sqrt(1 - rho_J^2))
};

// For the harmonic whose radial operator has the diagonal kdiag (HarmonicLines::kdiag).
OmegaEstimate estimate_omega(const LineCoefficients& coefficients, std::span<const double> kdiag);

// Relative cost of an SOR solve with this omega and line-Jacobi radius, for sharing harmonics out.
double sor_cost(double omega, double rho_jacobi);

}  // namespace diskgrav
