// The psi4 calculations of tests/data/wavefunctions/, each from its Molden and its FCHK file: the
// cases the density and ESP tests run over.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/chem/fchk_io.h"
#include "core/chem/molden_io.h"
#include "test_support.h"

namespace hvc::testing {

struct WavefunctionCase {
  const char* name;    // the calculation: water-ccpvdz, ...
  const char* format;  // "molden" or "fchk"
  // The data's path without its extension.
  std::string base() const { return test_data(std::string("wavefunctions/") + name); }
  StatusOr<Wavefunction> read() const {
    return std::string(format) == "molden" ? read_molden_file(base() + ".molden")
                                           : read_fchk_file(base() + ".fchk");
  }
};

inline auto psi4_wavefunction_cases() {
  return ::testing::Values(
      WavefunctionCase{"water-ccpvdz", "molden"}, WavefunctionCase{"water-ccpvdz", "fchk"},
      WavefunctionCase{"water-631gs", "molden"}, WavefunctionCase{"water-631gs", "fchk"},
      WavefunctionCase{"oh-uhf-ccpvdz", "molden"}, WavefunctionCase{"oh-uhf-ccpvdz", "fchk"},
      WavefunctionCase{"hf-ccpvqz", "molden"}, WavefunctionCase{"hf-ccpvqz", "fchk"});
}

// water_ccpvdz_molden, ...: a test name for a case.
inline std::string wavefunction_case_name(const ::testing::TestParamInfo<WavefunctionCase>& test) {
  std::string n = std::string(test.param.name) + "_" + test.param.format;
  for (char& ch : n) ch = ch == '-' ? '_' : ch;
  return n;
}

}  // namespace hvc::testing
