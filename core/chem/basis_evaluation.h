// A wavefunction's basis made ready for evaluation (kernels/chem/gaussian_basis.h): the shells
// as flat arrays with each primitive's normalisation and the contraction's folded into its
// coefficient, and the occupied orbitals. The density on a grid from it, on this machine's cores
// (the CPU reference; the backends' evaluators come with the fields issue's next part).
#pragma once

#include <vector>

#include "core/chem/wavefunction.h"
#include "core/field/grid.h"
#include "core/field/scalar_field.h"
#include "core/util/status.h"
#include "kernels/chem/gaussian_basis.h"

namespace hvc {

struct EvaluationBasis {
  std::vector<BasisShell> shells;
  std::vector<double> exponents, coefficients;  // by primitive
  int functions = 0;
  // Occupied orbitals: occupation[i], and their coefficients, orbital-major.
  std::vector<double> occupation;
  std::vector<double> orbital_coefficients;
  // Each shell's functions as combinations of its Cartesian monomials x^a y^b z^c (in
  // cartesian_powers' order): functions x monomials, row-major, from cartesian_offset[shell].
  std::vector<double> cartesian_transform;
  std::vector<int> cartesian_offset;
  // The total density matrix over the functions (row-major), from the occupied orbitals.
  std::vector<double> density_matrix;
  std::vector<Atom> atoms;  // the nuclei of the ESP
};

// A shell's functions as combinations of its Cartesian monomials (functions x monomials,
// row-major, monomials in cartesian_powers' order): what the integrals are contracted with.
std::vector<double> monomial_transform(const BasisShell& s);

// Refuses a wavefunction with no occupied orbital, a shell with no primitive or a contraction of
// zero norm, naming the source and the shell.
StatusOr<EvaluationBasis> prepare_evaluation(const Wavefunction& w);

// rho(r) = sum_i occ_i psi_i(r)^2 at one point (e/bohr^3).
double density_at(const EvaluationBasis& b, Vec3d p);

// The density on every point of `grid` (e/bohr^3), over `threads` threads (0: one a core).
ScalarField density_on_grid(const EvaluationBasis& b, const Grid& grid, int threads = 0);

// V(C) = sum_A Z_A / |R_A - C| - sum_mn P_mn <m| 1/|r - C| |n> (hartree/e), the integrals by
// kernels/chem/nuclear_attraction.h. On a nucleus the nuclear term is infinite: returned as +inf.
double esp_at(const EvaluationBasis& b, Vec3d c);

// The ESP on every point of `grid` (hartree/e), over `threads` threads (0: one a core); a point on
// a nucleus gets the value 1e-3 bohr beside it (a cube holds no infinity). No shell pair is
// screened yet: every point costs every pair's integrals.
ScalarField esp_on_grid(const EvaluationBasis& b, const Grid& grid, int threads = 0);

}  // namespace hvc
