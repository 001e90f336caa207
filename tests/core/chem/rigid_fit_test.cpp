#include "core/chem/rigid_fit.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hvc {
namespace {

const std::vector<Atom> kMolecule = {{8, 0, {0.0, 0.0, 0.2}},
                                     {1, 0, {1.4, 0.1, -0.9}},
                                     {1, 0, {-1.5, 0.2, -0.8}},
                                     {6, 0, {0.3, 2.1, 0.5}}};

RigidMotion turn_about(Vec3d axis, double degrees, Vec3d shift) {
  axis = axis * (1.0 / length(axis));
  const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
  auto column = [&](Vec3d e) {
    return e * c + cross(axis, e) * s + axis * (dot(axis, e) * (1 - c));
  };
  RigidMotion m;
  m.rotation = mat3_from_columns(column({1, 0, 0}), column({0, 1, 0}), column({0, 0, 1}));
  m.translation = shift;
  return m;
}

std::vector<Atom> moved(const std::vector<Atom>& atoms, const RigidMotion& m) {
  std::vector<Atom> out = atoms;
  for (Atom& a : out) a.pos_bohr = m.apply(a.pos_bohr);
  return out;
}

TEST(RigidFit, UndoesARotationAndATranslation) {
  for (double degrees : {0.0, 3.0, 40.0, 179.0}) {
    const RigidMotion m = turn_about({0.3, -1.0, 0.5}, degrees, {1.5, -0.2, 3.0});
    auto fit = fit_rigid_motion(moved(kMolecule, m), kMolecule);
    ASSERT_TRUE(fit.ok()) << fit.status().to_string();
    EXPECT_LT(fit->rmsd_bohr, 1e-9) << degrees;
    EXPECT_NEAR(fit->motion.angle_deg(), degrees, 1e-6);
    const auto back = moved(moved(kMolecule, m), fit->motion);
    for (std::size_t i = 0; i < back.size(); ++i) {
      EXPECT_LT(length(back[i].pos_bohr - kMolecule[i].pos_bohr), 1e-9) << degrees << " " << i;
    }
  }
}

TEST(RigidFit, NeverAnswersWithAReflection) {
  std::vector<Atom> mirror = kMolecule;
  for (Atom& a : mirror) a.pos_bohr.x = -a.pos_bohr.x;
  auto fit = fit_rigid_motion(mirror, kMolecule);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(determinant(fit->motion.rotation), 1.0, 1e-9);
  EXPECT_GT(fit->rmsd_bohr, 0.1) << "a mirror image cannot be turned onto the molecule";
}

TEST(RigidFit, HeavyAtomsWeighMoreThanHydrogens) {
  // Only a hydrogen moved: the fit keeps the heavy atoms nearly still.
  std::vector<Atom> bent = kMolecule;
  bent[1].pos_bohr = bent[1].pos_bohr + Vec3d{0, 1.0, 0};
  auto fit = fit_rigid_motion(bent, kMolecule);
  ASSERT_TRUE(fit.ok());
  const auto aligned = moved(bent, fit->motion);
  // (mass-weighted: O and C move under 0.1 bohr; a fit weighing every atom alike, ~0.25)
  EXPECT_LT(length(aligned[0].pos_bohr - kMolecule[0].pos_bohr), 0.1);
  EXPECT_LT(length(aligned[3].pos_bohr - kMolecule[3].pos_bohr), 0.1);
}

TEST(RigidFit, RefusesAnotherAtomOrder) {
  std::vector<Atom> swapped = kMolecule;
  std::swap(swapped[0], swapped[3]);
  auto fit = fit_rigid_motion(swapped, kMolecule);
  ASSERT_FALSE(fit.ok());
  EXPECT_NE(fit.status().message().find("atom 0 is C here and O in the reference"),
            std::string::npos)
      << fit.status().message();
  EXPECT_FALSE(fit_rigid_motion({kMolecule[0]}, kMolecule).ok());
}

}  // namespace
}  // namespace hvc
