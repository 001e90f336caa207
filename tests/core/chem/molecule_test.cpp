#include "core/chem/molecule.h"

#include <gtest/gtest.h>

#include "core/chem/elements.h"
#include "core/data/builtin.h"
#include "core/field/cube_io.h"

namespace hvc {
namespace {

TEST(Elements, MapsSymbolsAndNumbersBothWays) {
  EXPECT_EQ(element_symbol(7), "N");
  EXPECT_EQ(element_symbol(0), "X");
  EXPECT_EQ(element_symbol(200), "?");
  EXPECT_EQ(*atomic_number("n"), 7);
  EXPECT_EQ(*atomic_number("Cl"), 17);
  EXPECT_FALSE(atomic_number("Xx").has_value());
  EXPECT_DOUBLE_EQ(covalent_radius_angstrom(6), 0.76);
}

TEST(FindBonds, BondsHcnAsHCAndCNButNotHN) {
  auto cube = read_cube_file(builtin_data_dir() + "/hcn-hnc/frame00-hcn.density.cube.gz");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  const auto bonds = find_bonds(cube->atoms);
  ASSERT_EQ(bonds.size(), 2u);
  EXPECT_EQ(bond_label(cube->atoms, bonds[0]), "H-C");
  EXPECT_EQ(bond_label(cube->atoms, bonds[1]), "C-N");
}

TEST(FindBonds, BondsHncThroughNitrogen) {
  auto cube = read_cube_file(builtin_data_dir() + "/hcn-hnc/frame10-hnc.density.cube.gz");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  const auto bonds = find_bonds(cube->atoms);
  ASSERT_EQ(bonds.size(), 2u);
  EXPECT_EQ(bond_label(cube->atoms, bonds[0]), "H-N");
  EXPECT_EQ(bond_label(cube->atoms, bonds[1]), "C-N");
}

TEST(FindBonds, IgnoresDummyCentresAndCoincidentAtoms) {
  std::vector<Atom> atoms = {{6, 0, {0, 0, 0}}, {0, 0, {1, 0, 0}}, {6, 0, {0.1, 0, 0}}};
  EXPECT_TRUE(find_bonds(atoms).empty());
}

}  // namespace
}  // namespace hvc
