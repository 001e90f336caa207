// Molden files as psi4, ORCA, Molpro, NWChem, Turbomole, CFOUR and xtb write them: [Atoms] in
// bohr (AU) or angstrom (Angs), [GTO] (s p d f g and sp shells, Fortran D exponents), the
// spherical flags [5D] (d and f), [5D10F], [7F], [5D7F], [9G] (else Cartesian, as the format's
// default), and [MO] with Sym, Ene, Spin and Occup. Sections the reader has no use for ([Title],
// [FREQ], [GEOCONV], ...) are skipped. Errors name the file and the line.
#pragma once

#include <string>

#include "core/chem/wavefunction.h"
#include "core/util/status.h"

namespace hvc {

StatusOr<Wavefunction> read_molden_file(const std::string& path);
// The same parser over text in memory; `name` begins messages.
StatusOr<Wavefunction> read_molden_text(std::string text, const std::string& name);

}  // namespace hvc
