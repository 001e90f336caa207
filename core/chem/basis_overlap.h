// Overlap integrals of Cartesian Gaussian shells (Obara-Saika recurrences), on the host: what
// tells which normalisation a file's orbitals were written for (each orbital of a one-determinant
// wavefunction has unit norm, <psi|S|psi> = 1, in the right one).
#pragma once

#include <vector>

#include "core/chem/wavefunction.h"

namespace hvc {

// The overlap matrix over the basis functions (row-major, function_count^2), every shell
// Cartesian; `axial`: all of a shell's functions share x^l's normalisation (else each is
// normalised on its own). Pure shells are refused by returning an empty matrix.
std::vector<double> cartesian_overlap_matrix(const Wavefunction& w, bool axial);

// The largest |<psi_i|S|psi_i> - 1| over the occupied orbitals.
double largest_norm_error(const Wavefunction& w, const std::vector<double>& overlap);

}  // namespace hvc
