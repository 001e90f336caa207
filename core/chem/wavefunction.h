// A one-determinant wavefunction as quantum chemistry programs keep it (Molden files, Gaussian's
// formatted checkpoints): the atoms, contracted Gaussian shells, and molecular orbitals with
// occupations (and, where the file has one, the total density matrix). The readers
// (core/chem/molden_io.h, core/chem/fchk_io.h) keep each file's own numbers and say which
// conventions they follow, so that evaluating the fields (issue: fields from the wavefunction)
// applies one normalisation in one place. Lengths in bohr.
#pragma once

#include <string>
#include <vector>

#include "core/chem/molecule.h"

namespace hvc {

// The order of a Cartesian shell's functions, which the formats disagree on beyond f.
enum class CartesianOrder {
  // Molden's: d xx yy zz xy xz yz; f xxx yyy zzz xyy xxy xxz xzz yzz yyz xyz; g xxxx yyyy zzzz
  // xxxy xxxz yyyx yyyz zzzx zzzy xxyy xxzz yyzz xxyz yyxz zzxy.
  kMolden,
  // Gaussian's (FCHK): d and f as Molden's; g zzzz yzzz yyzz yyyz yyyy xzzz xyzz xyyz xyyy xxzz
  // xxyz xxyy xxxz xxxy xxxx.
  kGaussian,
};

struct GaussianShell {
  int l = 0;          // 0 s, 1 p, 2 d, 3 f, 4 g
  bool pure = false;  // 2l+1 real spherical functions (m = 0, +1, -1, +2, -2, ...), else Cartesian
  int atom = 0;       // index into Wavefunction::atoms
  Vec3d centre{};     // bohr
  std::vector<double> exponents;     // bohr^-2, one per primitive
  std::vector<double> coefficients;  // as the file gives them, one per primitive

  int function_count() const { return pure ? 2 * l + 1 : (l + 1) * (l + 2) / 2; }
};

struct MolecularOrbital {
  double energy = 0;      // hartree
  double occupation = 0;  // electrons (0..2 for a restricted orbital, 0..1 for a spin orbital)
  bool beta = false;      // a beta spin orbital of an unrestricted wavefunction
  std::string symmetry;
  std::vector<double> coefficients;  // one per basis function, in the shells' order
};

struct Wavefunction {
  std::string source;  // the file it was read from
  std::vector<Atom> atoms;
  std::vector<GaussianShell> shells;
  CartesianOrder cartesian_order = CartesianOrder::kMolden;
  std::vector<MolecularOrbital> orbitals;
  // The total density matrix over the basis functions, lower triangle packed row by row
  // (FCHK's "Total SCF Density"); empty where the file has none (Molden: from the orbitals).
  std::vector<double> total_density;
  // The Cartesian functions of each shell share x^l's normalisation instead of each having its
  // own (the Molden files of psi4 1.3.2 and older: xy, xz, yz come sqrt(3) too large otherwise).
  // The Molden reader tells by the orbitals' norms (core/chem/basis_overlap.h).
  bool axial_cartesian = false;
  // What reading found worth saying (the normalisation it chose, and why).
  std::vector<std::string> notes;

  int function_count() const;
  int max_l() const;
  double electron_count() const;  // the orbitals' occupations summed
};

}  // namespace hvc
