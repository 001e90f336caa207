// Gaussian formatted checkpoint files (FCHK), as Gaussian's formchk and psi4's fchk() write
// them: the atoms, the shells (s, p, sp, Cartesian or pure d, f, g: shell types -4..4), the
// contraction coefficients (with P(S=P) for sp shells), the alpha (and beta) orbitals with their
// energies, occupations from the electron counts, and the Total SCF Density. Errors name the file
// and, where a record is malformed, its line.
#pragma once

#include <string>

#include "core/chem/wavefunction.h"
#include "core/util/status.h"

namespace hvc {

class TextSource;

StatusOr<Wavefunction> read_fchk_file(const std::string& path);
// The same parser over text in memory; `name` begins messages.
StatusOr<Wavefunction> read_fchk_text(std::string text, const std::string& name);
StatusOr<Wavefunction> read_fchk(TextSource& source);

}  // namespace hvc
