// Atoms from the electron density (the paper's atom centres): the density's maxima
// (core/chem/atom_centres.h) matched to the atoms a cube file states, or standing for them where
// the file states none.
#pragma once

#include <string>
#include <vector>

#include "core/chem/molecule.h"
#include "core/field/scalar_field.h"
#include "core/util/status.h"

namespace hvc {

struct MatchedAtoms {
  std::vector<Atom> atoms;      // the stated atoms, moved to their maxima where found
  std::vector<int> unresolved;  // stated atoms with no maximum within the match radius
  double worst_heavy_bohr = 0;  // distance from a stated heavy atom to its maximum
  double worst_hydrogen_bohr = 0;
};

// Each stated atom (heavy atoms first, so a hydrogen never takes its neighbour's peak) takes the
// nearest free maximum within match_bohr.
MatchedAtoms match_density_maxima(const ScalarField& density, const std::vector<Atom>& stated,
                                  double match_bohr = 0.6);

// The maxima as atoms of unknown element (Z = 0), ordered to follow `previous` (each takes the
// nearest maximum of this frame), or by density where previous is empty. The count must match
// previous's; the error says what a user sees.
StatusOr<std::vector<Atom>> unnamed_atoms_from_density(const ScalarField& density,
                                                       const std::vector<Atom>& previous,
                                                       const std::string& frame);

// Whether a file's atom list names real atoms (not empty, not all dummies).
bool states_real_atoms(const std::vector<Atom>& atoms);

}  // namespace hvc
