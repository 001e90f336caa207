// The Molden and FCHK readers over psi4's files of four calculations (tests/data/wavefunctions/):
// each calculation read from both formats gives the same molecule, basis and orbitals; bad files
// are refused naming the file and the line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/chem/basis_overlap.h"
#include "core/chem/elements.h"
#include "core/chem/fchk_io.h"
#include "core/chem/molden_io.h"
#include "test_support.h"

namespace hvc {
namespace {

std::string data(const std::string& name) { return testing::test_data("wavefunctions/" + name); }

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Expected {
  const char* name;
  int atoms, shells, functions, max_l;
  bool pure;
  double electrons;
  bool unrestricted;
};

class BothFormats : public ::testing::TestWithParam<Expected> {};

TEST_P(BothFormats, GiveTheSameMoleculeBasisAndOrbitals) {
  const Expected e = GetParam();
  auto molden = read_molden_file(data(std::string(e.name) + ".molden"));
  ASSERT_TRUE(molden.ok()) << molden.status().to_string();
  auto fchk = read_fchk_file(data(std::string(e.name) + ".fchk"));
  ASSERT_TRUE(fchk.ok()) << fchk.status().to_string();
  for (const Wavefunction* w : {&*molden, &*fchk}) {
    SCOPED_TRACE(w->source);
    EXPECT_EQ(static_cast<int>(w->atoms.size()), e.atoms);
    EXPECT_EQ(static_cast<int>(w->shells.size()), e.shells);
    EXPECT_EQ(w->function_count(), e.functions);
    EXPECT_EQ(w->max_l(), e.max_l);
    EXPECT_NEAR(w->electron_count(), e.electrons, 1e-9);
    for (const auto& s : w->shells) {
      if (s.l >= 2) {
        EXPECT_EQ(s.pure, e.pure) << "l=" << s.l;
      }
    }
    for (const auto& o : w->orbitals)
      ASSERT_EQ(static_cast<int>(o.coefficients.size()), e.functions);
    const bool has_beta =
        std::any_of(w->orbitals.begin(), w->orbitals.end(), [](const auto& o) { return o.beta; });
    EXPECT_EQ(has_beta, e.unrestricted);
  }
  EXPECT_EQ(molden->cartesian_order, CartesianOrder::kMolden);
  EXPECT_EQ(fchk->cartesian_order, CartesianOrder::kGaussian);
  for (std::size_t a = 0; a < molden->atoms.size(); ++a) {
    EXPECT_EQ(molden->atoms[a].z, fchk->atoms[a].z);
    EXPECT_LT(length(molden->atoms[a].pos_bohr - fchk->atoms[a].pos_bohr), 1e-6);
  }
  for (std::size_t s = 0; s < molden->shells.size(); ++s) {
    const auto& m = molden->shells[s];
    const auto& f = fchk->shells[s];
    EXPECT_EQ(m.l, f.l);
    EXPECT_EQ(m.atom, f.atom);
    ASSERT_EQ(m.exponents.size(), f.exponents.size());
    for (std::size_t p = 0; p < m.exponents.size(); ++p) {
      EXPECT_NEAR(m.exponents[p], f.exponents[p], 1e-8 * f.exponents[p]);
    }
    EXPECT_LT(length(m.centre - f.centre), 1e-6);
  }
  // The same orbital energies, in the same order (alpha first).
  ASSERT_EQ(molden->orbitals.size(), fchk->orbitals.size());
  for (std::size_t i = 0; i < molden->orbitals.size(); ++i) {
    EXPECT_NEAR(molden->orbitals[i].energy, fchk->orbitals[i].energy, 1e-7) << "orbital " << i;
    EXPECT_EQ(molden->orbitals[i].beta, fchk->orbitals[i].beta);
    EXPECT_NEAR(molden->orbitals[i].occupation, fchk->orbitals[i].occupation, 1e-9);
  }
  EXPECT_FALSE(fchk->total_density.empty());
  EXPECT_EQ(fchk->total_density.size(), std::size_t(e.functions) * (e.functions + 1) / 2);
}

INSTANTIATE_TEST_SUITE_P(Psi4, BothFormats,
                         ::testing::Values(Expected{"water-ccpvdz", 3, 12, 24, 2, true, 10, false},
                                           Expected{"water-631gs", 3, 10, 19, 2, false, 10, false},
                                           Expected{"oh-uhf-ccpvdz", 2, 9, 19, 2, true, 9, true},
                                           Expected{"hf-ccpvqz", 2, 25, 85, 4, true, 10, false}),
                         [](const auto& test) {
                           std::string n = test.param.name;
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

void expect_refused(StatusOr<Wavefunction> w, const std::vector<std::string>& named) {
  ASSERT_FALSE(w.ok());
  for (const auto& n : named) {
    EXPECT_NE(w.status().message().find(n), std::string::npos)
        << w.status().message() << " should name " << n;
  }
}

TEST(WavefunctionReaders, Psi4sCartesianMoldenIsToldApartByTheOrbitalsNorms) {
  auto molden = read_molden_file(data("water-631gs.molden"));
  ASSERT_TRUE(molden.ok());
  EXPECT_TRUE(molden->axial_cartesian) << "psi4 1.3.2 writes xy, xz, yz sqrt(3) too large";
  ASSERT_EQ(molden->notes.size(), 1u);
  EXPECT_NE(molden->notes[0].find("psi4"), std::string::npos) << molden->notes[0];
  EXPECT_LT(largest_norm_error(*molden, cartesian_overlap_matrix(*molden, true)), 1e-6);
  auto fchk = read_fchk_file(data("water-631gs.fchk"));
  ASSERT_TRUE(fchk.ok());
  EXPECT_FALSE(fchk->axial_cartesian);
  EXPECT_LT(largest_norm_error(*fchk, cartesian_overlap_matrix(*fchk, false)), 1e-6)
      << "the FCHK's orbitals are normalised with each function on its own";
  EXPECT_GT(largest_norm_error(*fchk, cartesian_overlap_matrix(*fchk, true)), 1e-3);
  EXPECT_TRUE(
      cartesian_overlap_matrix(*read_molden_file(data("water-ccpvdz.molden")), false).empty())
      << "pure shells are not this check's";
}

TEST(WavefunctionReaders, BadMoldenFilesAreRefusedNamingTheLine) {
  const std::string good = text_of(data("water-ccpvdz.molden"));
  expect_refused(read_molden_text("", "empty.molden"), {"empty.molden", "empty"});
  std::string h_shell = good;
  h_shell.replace(h_shell.find(" d    1"), 2, " h");
  expect_refused(read_molden_text(h_shell, "h.molden"), {"h.molden:", "'h'", "h and above"});
  std::string unit = good;
  unit.replace(unit.find("(AU)"), 4, "(furlongs)");
  expect_refused(read_molden_text(unit, "unit.molden"), {"unit.molden:2:", "(AU) or (Angs)"});
  expect_refused(read_molden_text(good.substr(0, good.find("[MO]")), "no-mo.molden"),
                 {"no-mo.molden", "no [MO]"});
  std::string bad_coefficient = good;
  const auto at = bad_coefficient.find("Occup=");
  bad_coefficient.replace(bad_coefficient.find('\n', at) + 1, 4, "  x ");
  expect_refused(read_molden_text(bad_coefficient, "coef.molden"),
                 {"coef.molden:", "index coefficient"});
  // Cartesian d read as if spherical: more coefficients than functions.
  std::string flags = text_of(data("water-631gs.molden"));
  flags.replace(flags.find("[MO]"), 4, "[5D]\n[MO]");
  expect_refused(read_molden_text(flags, "flags.molden"), {"flags.molden", "[5D]/[7F]/[9G]"});
}

TEST(WavefunctionReaders, AMoldenFileInAngstromIsReadInBohr) {
  std::string text = text_of(data("water-ccpvdz.molden"));
  auto bohr = read_molden_text(text, "au.molden");
  ASSERT_TRUE(bohr.ok());
  // The same atoms written in angstrom.
  std::ostringstream atoms;
  atoms.precision(12);
  atoms << "[Atoms] (Angs)\n";
  for (std::size_t a = 0; a < bohr->atoms.size(); ++a) {
    const auto p = bohr->atoms[a].pos_bohr * (1.0 / kBohrPerAngstrom);
    atoms << "X " << a + 1 << " " << bohr->atoms[a].z << " " << p.x << " " << p.y << " " << p.z
          << "\n";
  }
  const auto begin = text.find("[Atoms]"), end = text.find("[GTO]");
  text.replace(begin, end - begin, atoms.str());
  auto angs = read_molden_text(text, "angs.molden");
  ASSERT_TRUE(angs.ok()) << angs.status().to_string();
  for (std::size_t a = 0; a < bohr->atoms.size(); ++a) {
    EXPECT_LT(length(angs->atoms[a].pos_bohr - bohr->atoms[a].pos_bohr), 1e-9);
  }
}

TEST(WavefunctionReaders, BadFchkFilesAreRefusedNamingTheRecord) {
  const std::string good = text_of(data("water-ccpvdz.fchk"));
  const auto shell_types = good.find("Shell types");
  std::string short_array = good;
  const auto n_at = short_array.find("N=", shell_types);
  short_array.replace(n_at, 14, "N=          13");
  expect_refused(read_fchk_text(short_array, "short.fchk"), {"short.fchk"});
  expect_refused(read_fchk_text(good.substr(0, shell_types), "cut.fchk"),
                 {"cut.fchk", "Shell types"});
  std::string bad_value = good;
  const auto line = bad_value.find('\n', bad_value.find("Primitive exponents"));
  bad_value.replace(line + 1, 4, "abcd");
  expect_refused(read_fchk_text(bad_value, "value.fchk"), {"value.fchk:", "not a number"});
  expect_refused(read_fchk_text("title only\n", "title.fchk"), {"title.fchk", "title"});
}

}  // namespace
}  // namespace hvc
