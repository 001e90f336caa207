#include "core/chem/molecule.h"

#include "core/chem/elements.h"

namespace hvc {

std::vector<Bond> find_bonds(const std::vector<Atom>& atoms, const BondRule& rule) {
  std::vector<Bond> bonds;
  const int n = static_cast<int>(atoms.size());
  for (int a = 0; a < n; ++a) {
    if (atoms[a].z <= 0) continue;
    for (int b = a + 1; b < n; ++b) {
      if (atoms[b].z <= 0) continue;
      const double d = length(atoms[a].pos_bohr - atoms[b].pos_bohr) / kBohrPerAngstrom;
      const double limit = covalent_radius_angstrom(atoms[a].z) +
                           covalent_radius_angstrom(atoms[b].z) + rule.tolerance_angstrom;
      if (d >= rule.min_distance_angstrom && d <= limit) bonds.push_back({a, b});
    }
  }
  return bonds;
}

std::string bond_label(const std::vector<Atom>& atoms, const Bond& bond) {
  return std::string(element_symbol(atoms[bond.a].z)) + "-" +
         std::string(element_symbol(atoms[bond.b].z));
}

}  // namespace hvc
