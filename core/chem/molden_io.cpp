#include "core/chem/molden_io.h"

#include <algorithm>
#include <cctype>
#include <memory>

#include "core/chem/basis_overlap.h"
#include "core/chem/elements.h"
#include "core/util/numbers.h"
#include "core/util/text_source.h"

namespace hvc {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

int shell_l(std::string_view type) {
  const std::string t = lower(type);
  if (t == "s") return 0;
  if (t == "p") return 1;
  if (t == "d") return 2;
  if (t == "f") return 3;
  if (t == "g") return 4;
  if (t == "sp") return -1;
  return -2;
}

class MoldenParser {
 public:
  explicit MoldenParser(TextSource& src) : src_(src) {}

  StatusOr<Wavefunction> parse() {
    out_.source = src_.name();
    out_.cartesian_order = CartesianOrder::kMolden;
    std::string_view line;
    bool have_line = next(line);
    if (!have_line) return error("an empty file, not a Molden file");
    bool seen_gto = false, seen_mo = false, seen_atoms = false;
    while (have_line) {
      const std::string_view t = trim(line);
      if (t.empty() || t.front() != '[') {
        have_line = next(line);
        continue;
      }
      const std::string section = lower(t.substr(0, t.find(']') + 1));
      const std::string rest = lower(t.substr(std::min(t.size(), t.find(']') + 1)));
      if (section == "[atoms]") {
        HVC_RETURN_IF_ERROR(atoms(rest, line, have_line));
        seen_atoms = true;
      } else if (section == "[gto]") {
        HVC_RETURN_IF_ERROR(gto(line, have_line));
        seen_gto = true;
      } else if (section == "[mo]") {
        HVC_RETURN_IF_ERROR(mo(line, have_line));
        seen_mo = true;
      } else {
        if (section == "[5d]" || section == "[5d7f]") pure_d_ = pure_f_ = true;
        if (section == "[5d10f]") pure_d_ = true;
        if (section == "[7f]") pure_f_ = true;
        if (section == "[9g]") pure_g_ = true;
        have_line = next(line);
      }
    }
    if (!src_.status().ok()) return src_.status();
    if (!seen_atoms) return file_error("no [Atoms] section");
    if (!seen_gto) return file_error("no [GTO] section (the basis set)");
    if (!seen_mo) return file_error("no [MO] section (the orbitals)");
    for (GaussianShell& s : out_.shells) {
      s.pure = (s.l == 2 && pure_d_) || (s.l == 3 && pure_f_) || (s.l == 4 && pure_g_);
      if (s.atom < 0 || s.atom >= static_cast<int>(out_.atoms.size())) {
        return file_error("[GTO] names atom " + std::to_string(s.atom + 1) + " of " +
                          std::to_string(out_.atoms.size()));
      }
      s.centre = out_.atoms[s.atom].pos_bohr;
    }
    const int functions = out_.function_count();
    for (std::size_t i = 0; i < out_.orbitals.size(); ++i) {
      auto& c = out_.orbitals[i].coefficients;
      if (static_cast<int>(c.size()) > functions) {
        return file_error("orbital " + std::to_string(i + 1) + " has " + std::to_string(c.size()) +
                          " coefficients for " + std::to_string(functions) +
                          " basis functions (are the [5D]/[7F]/[9G] flags right?)");
      }
      c.resize(functions, 0.0);  // Molden may leave out zero coefficients
    }
    choose_cartesian_normalisation();
    return std::move(out_);
  }

 private:
  bool next(std::string_view& line) { return src_.next_line(line); }
  Status error(const std::string& what) const {
    return invalid_argument(src_.name() + ":" + std::to_string(src_.line_number()) + ": " + what);
  }
  Status file_error(const std::string& what) const {
    return invalid_argument(src_.name() + ": " + what);
  }
  static bool is_section(std::string_view line) {
    const auto t = trim(line);
    return !t.empty() && t.front() == '[';
  }

  Status atoms(const std::string& unit, std::string_view& line, bool& have_line) {
    const bool angstrom = unit.find("ang") != std::string::npos;
    if (!angstrom && unit.find("au") == std::string::npos) {
      return error("[Atoms] needs its unit: (AU) or (Angs)");
    }
    while ((have_line = next(line)) && !is_section(line)) {
      if (trim(line).empty()) continue;
      std::string_view w[7];
      if (split_tokens(line, w, 7) < 6) return error("expected 'name index Z x y z'");
      const auto z = parse_integer(w[2]);
      const auto x = parse_real(w[3]), y = parse_real(w[4]), zz = parse_real(w[5]);
      if (!z || *z < 0 || *z > 118) return error("'" + std::string(w[2]) + "' is no atomic number");
      if (!x || !y || !zz) return error("expected three coordinates");
      const double scale = angstrom ? kBohrPerAngstrom : 1.0;
      out_.atoms.push_back({static_cast<int>(*z), double(*z), Vec3d{*x, *y, *zz} * scale});
    }
    if (out_.atoms.empty()) return error("[Atoms] lists no atom");
    return ok_status();
  }

  Status gto(std::string_view& line, bool& have_line) {
    int atom = -1;
    while ((have_line = next(line)) && !is_section(line)) {
      std::string_view w[4];
      const int n = split_tokens(line, w, 4);
      if (n == 0) {
        atom = -1;  // a blank line ends an atom's shells
        continue;
      }
      const auto index = parse_integer(w[0]);
      if (atom < 0) {
        if (!index || *index < 1)
          return error("expected an atom's number, got '" + std::string(w[0]) + "'");
        atom = static_cast<int>(*index) - 1;
        continue;
      }
      const int l = shell_l(w[0]);
      if (l == -2) {
        return error("'" + std::string(w[0]) +
                     "' is no shell type read here (s, p, d, f, g, sp; h and above are not)");
      }
      const auto count = n >= 2 ? parse_integer(w[1]) : std::nullopt;
      if (!count || *count < 1 || *count > 100)
        return error("expected the shell's primitive count");
      GaussianShell shell, p_part;
      shell.l = l == -1 ? 0 : l;
      shell.atom = p_part.atom = atom;
      p_part.l = 1;
      for (long long k = 0; k < *count; ++k) {
        if (!(have_line = next(line)))
          return error("the shell ends after " + std::to_string(k) + " primitives");
        std::string_view p[3];
        const int m = split_tokens(line, p, 3);
        const auto e = m >= 2 ? parse_real(p[0]) : std::nullopt;
        const auto c = m >= 2 ? parse_real(p[1]) : std::nullopt;
        if (!e || !c || !(*e > 0)) return error("expected 'exponent coefficient' (exponent > 0)");
        shell.exponents.push_back(*e);
        shell.coefficients.push_back(*c);
        if (l == -1) {
          const auto cp = m >= 3 ? parse_real(p[2]) : std::nullopt;
          if (!cp) return error("an sp shell's primitive needs its p coefficient too");
          p_part.exponents.push_back(*e);
          p_part.coefficients.push_back(*cp);
        }
      }
      out_.shells.push_back(std::move(shell));
      if (l == -1) out_.shells.push_back(std::move(p_part));
    }
    if (out_.shells.empty()) return error("[GTO] lists no shell");
    return ok_status();
  }

  Status mo(std::string_view& line, bool& have_line) {
    MolecularOrbital* current = nullptr;
    bool in_coefficients = false;
    while ((have_line = next(line)) && !is_section(line)) {
      const auto t = trim(line);
      if (t.empty()) continue;
      const auto eq = t.find('=');
      if (eq != std::string_view::npos) {
        const std::string key = lower(trim(t.substr(0, eq)));
        const std::string_view value = trim(t.substr(eq + 1));
        if (current == nullptr || in_coefficients) {
          out_.orbitals.emplace_back();
          current = &out_.orbitals.back();
          in_coefficients = false;
        }
        if (key == "ene") {
          const auto v = parse_real(value);
          if (!v) return error("Ene= needs a number");
          current->energy = *v;
        } else if (key == "occup") {
          const auto v = parse_real(value);
          if (!v || *v < 0 || *v > 2) return error("Occup= needs a number in [0, 2]");
          current->occupation = *v;
        } else if (key == "spin") {
          current->beta = lower(value) == "beta";
        } else if (key == "sym") {
          current->symmetry = std::string(value);
        }
        continue;
      }
      if (current == nullptr) return error("a coefficient before any orbital's Ene=/Occup=");
      std::string_view w[2];
      const auto i = split_tokens(t, w, 2) == 2 ? parse_integer(w[0]) : std::nullopt;
      const auto c = i ? parse_real(w[1]) : std::nullopt;
      if (!i || *i < 1 || *i > 100000 || !c) return error("expected 'index coefficient'");
      auto& cs = current->coefficients;
      if (cs.size() < static_cast<std::size_t>(*i)) cs.resize(static_cast<std::size_t>(*i), 0.0);
      cs[static_cast<std::size_t>(*i) - 1] = *c;
      in_coefficients = true;
    }
    if (out_.orbitals.empty()) return error("[MO] lists no orbital");
    return ok_status();
  }

  // Molden's convention normalises each Cartesian function on its own; psi4 1.3.2 and older
  // wrote coefficients for functions that share x^l's normalisation. The occupied orbitals have
  // unit norm in the convention they were written for: that one is taken.
  void choose_cartesian_normalisation() {
    bool cartesian = false;
    for (const GaussianShell& s : out_.shells) {
      if (s.l >= 2 && s.pure) return;  // the question is about Cartesian files only
      cartesian = cartesian || s.l >= 2;
    }
    if (!cartesian) return;
    const double own = largest_norm_error(out_, cartesian_overlap_matrix(out_, false));
    if (own < 1e-4) return;
    const double axial = largest_norm_error(out_, cartesian_overlap_matrix(out_, true));
    char text[300];
    if (axial < 1e-4) {
      out_.axial_cartesian = true;
      std::snprintf(text, sizeof text,
                    "the orbitals are normalised for Cartesian functions that share x^l's "
                    "normalisation (as psi4 1.3.2 writes Molden files; largest norm error %.1e, "
                    "against %.1e with each function normalised on its own)",
                    axial, own);
    } else {
      std::snprintf(text, sizeof text,
                    "the orbitals are not normalised with each Cartesian function normalised on "
                    "its own (largest norm error %.1e) nor with x^l's shared (%.1e): the fields "
                    "will be off",
                    own, axial);
    }
    out_.notes.push_back(text);
  }

  TextSource& src_;
  Wavefunction out_;
  bool pure_d_ = false, pure_f_ = false, pure_g_ = false;
};

}  // namespace

StatusOr<Wavefunction> read_molden_file(const std::string& path) {
  HVC_ASSIGN_OR_RETURN(auto src, TextSource::open_file(path));
  return MoldenParser(*src).parse();
}

StatusOr<Wavefunction> read_molden_text(std::string text, const std::string& name) {
  auto src = TextSource::from_string(std::move(text), name);
  return MoldenParser(*src).parse();
}

}  // namespace hvc
