#include "core/chem/wavefunction.h"

#include <algorithm>

namespace hvc {

int Wavefunction::function_count() const {
  int n = 0;
  for (const GaussianShell& s : shells) n += s.function_count();
  return n;
}

int Wavefunction::max_l() const {
  int l = 0;
  for (const GaussianShell& s : shells) l = std::max(l, s.l);
  return l;
}

double Wavefunction::electron_count() const {
  double n = 0;
  for (const MolecularOrbital& o : orbitals) n += o.occupation;
  return n;
}

}  // namespace hvc
