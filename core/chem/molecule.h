// Atoms and the bonds between them (balls-and-sticks model). Positions in bohr.
#pragma once

#include <string>
#include <vector>

#include "kernels/math/vec3.h"

namespace hvc {

struct Atom {
  int z = 0;            // nuclear charge / atomic number (0: dummy or ghost centre)
  double charge = 0.0;  // the cube file's second column (often Z or 0)
  Vec3d pos_bohr{};
};

struct Bond {
  int a = 0, b = 0;  // atom indices, a < b
  bool operator==(const Bond& o) const { return a == o.a && b == o.b; }
};

struct BondRule {
  // Bonded when distance <= r_a + r_b + tolerance (covalent radii), as Jmol and Open Babel do.
  double tolerance_angstrom = 0.45;
  double min_distance_angstrom = 0.16;  // closer than this is an input error, not a bond
};

std::vector<Bond> find_bonds(const std::vector<Atom>& atoms, const BondRule& rule = {});

// "N-C" style element pair for a bond, in the order given by the atoms.
std::string bond_label(const std::vector<Atom>& atoms, const Bond& bond);

}  // namespace hvc
