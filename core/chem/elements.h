// Periodic-table facts the renderer and the bond finder need.
#pragma once

#include <optional>
#include <string_view>

namespace hvc {

constexpr int kMaxAtomicNumber = 118;
constexpr double kBohrPerAngstrom = 1.0 / 0.529177210903;  // CODATA 2018

// "H", "C", ...; "X" for Z = 0 (dummy or ghost centre); "?" outside 0..118.
std::string_view element_symbol(int z);
// Case-insensitive symbol lookup ("n", "N" -> 7).
std::optional<int> atomic_number(std::string_view symbol);
// Single-bond covalent radius (Cordero et al., Dalton Trans. 2008), angstrom; 1.5 where the
// table has none, 0 for Z = 0.
double covalent_radius_angstrom(int z);

// Standard atomic weight (IUPAC 2021 abridged), dalton, for Z = 1..36; 2 Z beyond (the weights
// only rank atoms for alignment), 0 for Z = 0.
double atomic_mass_dalton(int z);

// Display colour of an element (Jmol's CPK palette), linear RGB in [0, 1]; pink for elements
// the table lacks.
struct ElementColour {
  float r, g, b;
};
ElementColour element_colour(int z);

}  // namespace hvc
