#include "core/chem/elements.h"

#include <array>
#include <cctype>

namespace hvc {
namespace {

constexpr std::array<std::string_view, kMaxAtomicNumber + 1> kSymbols = {
    "X",  "H",  "He", "Li", "Be", "B",  "C",  "N",  "O",  "F",  "Ne", "Na", "Mg", "Al", "Si",
    "P",  "S",  "Cl", "Ar", "K",  "Ca", "Sc", "Ti", "V",  "Cr", "Mn", "Fe", "Co", "Ni", "Cu",
    "Zn", "Ga", "Ge", "As", "Se", "Br", "Kr", "Rb", "Sr", "Y",  "Zr", "Nb", "Mo", "Tc", "Ru",
    "Rh", "Pd", "Ag", "Cd", "In", "Sn", "Sb", "Te", "I",  "Xe", "Cs", "Ba", "La", "Ce", "Pr",
    "Nd", "Pm", "Sm", "Eu", "Gd", "Tb", "Dy", "Ho", "Er", "Tm", "Yb", "Lu", "Hf", "Ta", "W",
    "Re", "Os", "Ir", "Pt", "Au", "Hg", "Tl", "Pb", "Bi", "Po", "At", "Rn", "Fr", "Ra", "Ac",
    "Th", "Pa", "U",  "Np", "Pu", "Am", "Cm", "Bk", "Cf", "Es", "Fm", "Md", "No", "Lr", "Rf",
    "Db", "Sg", "Bh", "Hs", "Mt", "Ds", "Rg", "Cn", "Nh", "Fl", "Mc", "Lv", "Ts", "Og"};

// Z = 1..96; carbon takes its sp3 value.
constexpr std::array<double, 97> kCovalentRadius = {
    0.00, 0.31, 0.28, 1.28, 0.96, 0.84, 0.76, 0.71, 0.66, 0.57, 0.58, 1.66, 1.41, 1.21,
    1.11, 1.07, 1.05, 1.02, 1.06, 2.03, 1.76, 1.70, 1.60, 1.53, 1.39, 1.39, 1.32, 1.26,
    1.24, 1.32, 1.22, 1.22, 1.20, 1.19, 1.20, 1.20, 1.16, 2.20, 1.95, 1.90, 1.75, 1.64,
    1.54, 1.47, 1.46, 1.42, 1.39, 1.45, 1.44, 1.42, 1.39, 1.39, 1.38, 1.39, 1.40, 2.44,
    2.15, 2.07, 2.04, 2.03, 2.01, 1.99, 1.98, 1.98, 1.96, 1.94, 1.92, 1.92, 1.89, 1.90,
    1.87, 1.87, 1.75, 1.70, 1.62, 1.51, 1.44, 1.41, 1.36, 1.36, 1.32, 1.45, 1.46, 1.48,
    1.40, 1.50, 1.50, 2.60, 2.21, 2.15, 2.06, 2.00, 1.96, 1.90, 1.87, 1.80, 1.69};

// Z = 0..36.
constexpr std::array<double, 37> kAtomicMass = {
    0.0,    1.008,  4.0026, 6.94,   9.0122, 10.81,  12.011, 14.007, 15.999, 18.998,
    20.180, 22.990, 24.305, 26.982, 28.085, 30.974, 32.06,  35.45,  39.95,  39.098,
    40.078, 44.956, 47.867, 50.942, 51.996, 54.938, 55.845, 58.933, 58.693, 63.546,
    65.38,  69.723, 72.630, 74.922, 78.971, 79.904, 83.798};

}  // namespace

double atomic_mass_dalton(int z) {
  if (z <= 0) return 0.0;
  if (z < static_cast<int>(kAtomicMass.size())) return kAtomicMass[static_cast<std::size_t>(z)];
  return 2.0 * z;
}

std::string_view element_symbol(int z) {
  if (z < 0 || z > kMaxAtomicNumber) return "?";
  return kSymbols[static_cast<std::size_t>(z)];
}

std::optional<int> atomic_number(std::string_view symbol) {
  for (int z = 1; z <= kMaxAtomicNumber; ++z) {
    const std::string_view s = kSymbols[static_cast<std::size_t>(z)];
    if (s.size() != symbol.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < s.size(); ++i) {
      same = same && std::tolower(static_cast<unsigned char>(s[i])) ==
                         std::tolower(static_cast<unsigned char>(symbol[i]));
    }
    if (same) return z;
  }
  return std::nullopt;
}

double covalent_radius_angstrom(int z) {
  if (z <= 0) return 0.0;
  if (z < static_cast<int>(kCovalentRadius.size()))
    return kCovalentRadius[static_cast<std::size_t>(z)];
  return 1.5;
}

ElementColour element_colour(int z) {
  switch (z) {
    case 1:
      return {1.00f, 1.00f, 1.00f};  // H
    case 5:
      return {1.00f, 0.71f, 0.71f};  // B
    case 6:
      return {0.56f, 0.56f, 0.56f};  // C
    case 7:
      return {0.19f, 0.31f, 0.97f};  // N
    case 8:
      return {1.00f, 0.05f, 0.05f};  // O
    case 9:
      return {0.56f, 0.88f, 0.31f};  // F
    case 15:
      return {1.00f, 0.50f, 0.00f};  // P
    case 16:
      return {1.00f, 1.00f, 0.19f};  // S
    case 17:
      return {0.12f, 0.94f, 0.12f};  // Cl
    default:
      return {1.00f, 0.08f, 0.58f};
  }
}

}  // namespace hvc
