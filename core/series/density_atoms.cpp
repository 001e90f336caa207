#include "core/series/density_atoms.h"

#include <algorithm>
#include <numeric>

#include "core/chem/atom_centres.h"

namespace hvc {

bool states_real_atoms(const std::vector<Atom>& atoms) {
  return std::any_of(atoms.begin(), atoms.end(), [](const Atom& a) { return a.z > 0; });
}

MatchedAtoms match_density_maxima(const ScalarField& density, const std::vector<Atom>& stated,
                                  double match_bohr) {
  const auto maxima = find_density_maxima(density);
  std::vector<bool> taken(maxima.size(), false);
  std::vector<int> order(stated.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return stated[a].z > stated[b].z; });
  MatchedAtoms out;
  out.atoms = stated;
  for (int i : order) {
    int best = -1;
    double best_d = match_bohr;
    for (std::size_t m = 0; m < maxima.size(); ++m) {
      const double d = length(maxima[m].pos_bohr - stated[i].pos_bohr);
      if (!taken[m] && d <= best_d) {
        best = static_cast<int>(m);
        best_d = d;
      }
    }
    if (best < 0) {
      out.unresolved.push_back(i);
      continue;
    }
    taken[static_cast<std::size_t>(best)] = true;
    out.atoms[i].pos_bohr = maxima[static_cast<std::size_t>(best)].pos_bohr;
    double& worst = stated[i].z == 1 ? out.worst_hydrogen_bohr : out.worst_heavy_bohr;
    worst = std::max(worst, best_d);
  }
  std::sort(out.unresolved.begin(), out.unresolved.end());
  return out;
}

StatusOr<std::vector<Atom>> unnamed_atoms_from_density(const ScalarField& density,
                                                       const std::vector<Atom>& previous,
                                                       const std::string& frame) {
  const auto maxima = find_density_maxima(density);
  if (maxima.empty()) {
    return invalid_argument(frame +
                            ": the file states no atoms and the density has no maximum "
                            "above 0.05 e/bohr^3 to stand for them");
  }
  std::vector<Atom> atoms;
  if (previous.empty()) {
    for (const auto& m : maxima) atoms.push_back({0, 0.0, m.pos_bohr});
    return atoms;
  }
  if (maxima.size() != previous.size()) {
    return invalid_argument(
        frame + ": the density shows " + std::to_string(maxima.size()) +
        " maxima where the frame before shows " + std::to_string(previous.size()) +
        " (an atom, often a hydrogen, is not resolved at this grid spacing); give the atoms in "
        "the cube files");
  }
  std::vector<bool> taken(maxima.size(), false);
  for (const Atom& p : previous) {
    std::size_t best = 0;
    double best_d = 1e300;
    for (std::size_t m = 0; m < maxima.size(); ++m) {
      const double d = length(maxima[m].pos_bohr - p.pos_bohr);
      if (!taken[m] && d < best_d) {
        best = m;
        best_d = d;
      }
    }
    taken[best] = true;
    atoms.push_back({0, 0.0, maxima[best].pos_bohr});
  }
  return atoms;
}

}  // namespace hvc
