#include "core/chem/fchk_io.h"

#include <cmath>
#include <map>

#include "core/util/numbers.h"
#include "core/util/text_source.h"

namespace hvc {

namespace {

// One record: a name, its type (I, R, C, L) and its values (scalars are arrays of one).
struct Record {
  char type = 'I';
  std::vector<double> values;
  int line = 0;
};

class FchkParser {
 public:
  explicit FchkParser(TextSource& src) : src_(src) {}

  StatusOr<std::map<std::string, Record>> records() {
    std::map<std::string, Record> out;
    std::string_view line;
    // Two title lines: the job's title, then the job type, method and basis.
    for (int i = 0; i < 2; ++i) {
      if (!src_.next_line(line)) return error("the file ends in its two title lines");
    }
    while (src_.next_line(line)) {
      if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      if (line.size() < 44) return error("expected a record's header (name, type, value or N=)");
      std::string name(line.substr(0, 40));
      name.erase(name.find_last_not_of(' ') + 1);
      Record r;
      r.type = line[43];
      r.line = src_.line_number();
      const std::string_view rest = line.substr(44);
      std::string_view w[2];
      const int n = split_tokens(rest, w, 2);
      if (n == 2 && w[0] == "N=") {
        const auto count = parse_integer(w[1]);
        if (!count || *count < 0 || *count > 100000000) return error("N= needs a count");
        if (r.type == 'C' || r.type == 'L') {  // text and logical arrays: skipped
          HVC_RETURN_IF_ERROR(skip_values(*count, r.type == 'C' ? 5 : 72));
          continue;
        }
        HVC_RETURN_IF_ERROR(values(*count, r.values));
      } else if (n >= 1) {
        if (r.type == 'I' || r.type == 'R') {
          const auto v = parse_real(w[0]);
          if (!v) return error("'" + name + "' needs a number");
          r.values.push_back(*v);
        }
      }
      out[name] = std::move(r);
    }
    if (!src_.status().ok()) return src_.status();
    return out;
  }

  Status error(const std::string& what) const {
    return invalid_argument(src_.name() + ":" + std::to_string(src_.line_number()) + ": " + what);
  }

 private:
  Status values(long long count, std::vector<double>& out) {
    out.reserve(static_cast<std::size_t>(count));
    std::string_view line;
    std::string_view w[8];
    while (static_cast<long long>(out.size()) < count) {
      if (!src_.next_line(line)) {
        return error("the file ends after " + std::to_string(out.size()) + " of " +
                     std::to_string(count) + " values");
      }
      const int n = split_tokens(line, w, 8);
      for (int i = 0; i < n; ++i) {
        const auto v = parse_real(w[i]);
        if (!v) return error("'" + std::string(w[i]) + "' is not a number");
        out.push_back(*v);
      }
    }
    if (static_cast<long long>(out.size()) != count) return error("more values than N= says");
    return ok_status();
  }

  Status skip_values(long long count, int per_line) {
    std::string_view line;
    for (long long lines = (count + per_line - 1) / per_line; lines > 0; --lines) {
      if (!src_.next_line(line)) return error("the file ends in a text array");
    }
    return ok_status();
  }

  TextSource& src_;
};

const std::vector<double>* find(const std::map<std::string, Record>& r, const std::string& name) {
  const auto it = r.find(name);
  return it == r.end() ? nullptr : &it->second.values;
}

}  // namespace

StatusOr<Wavefunction> read_fchk(TextSource& src) {
  FchkParser parser(src);
  HVC_ASSIGN_OR_RETURN(const auto records, parser.records());
  const std::string& file = src.name();
  auto need = [&](const std::string& name,
                  std::size_t count) -> StatusOr<const std::vector<double>*> {
    const auto* v = find(records, name);
    if (v == nullptr) return invalid_argument(file + ": no '" + name + "' record");
    if (count > 0 && v->size() != count) {
      return invalid_argument(file + ":" + std::to_string(records.at(name).line) + ": '" + name +
                              "' has " + std::to_string(v->size()) + " values, expected " +
                              std::to_string(count));
    }
    return v;
  };
  Wavefunction out;
  out.source = file;
  out.cartesian_order = CartesianOrder::kGaussian;
  HVC_ASSIGN_OR_RETURN(const auto* z, need("Atomic numbers", 0));
  HVC_ASSIGN_OR_RETURN(const auto* xyz, need("Current cartesian coordinates", 3 * z->size()));
  for (std::size_t a = 0; a < z->size(); ++a) {
    out.atoms.push_back({static_cast<int>((*z)[a]), (*z)[a],
                         Vec3d{(*xyz)[3 * a], (*xyz)[3 * a + 1], (*xyz)[3 * a + 2]}});
  }
  HVC_ASSIGN_OR_RETURN(const auto* types, need("Shell types", 0));
  const std::size_t shells = types->size();
  HVC_ASSIGN_OR_RETURN(const auto* prims, need("Number of primitives per shell", shells));
  HVC_ASSIGN_OR_RETURN(const auto* map, need("Shell to atom map", shells));
  std::size_t total = 0;
  for (double p : *prims) total += static_cast<std::size_t>(p);
  HVC_ASSIGN_OR_RETURN(const auto* exps, need("Primitive exponents", total));
  HVC_ASSIGN_OR_RETURN(const auto* coefs, need("Contraction coefficients", total));
  const auto* sp = find(records, "P(S=P) Contraction coefficients");
  const auto* centres = find(records, "Coordinates of each shell");
  std::size_t at = 0;
  for (std::size_t s = 0; s < shells; ++s) {
    const int type = static_cast<int>((*types)[s]);
    const int atom = static_cast<int>((*map)[s]) - 1;
    if (type < -4 || type > 4 || atom < 0 || atom >= static_cast<int>(out.atoms.size())) {
      return invalid_argument(file + ": shell " + std::to_string(s + 1) + " has type " +
                              std::to_string(type) + " on atom " + std::to_string(atom + 1) +
                              " (types -4..4 on atoms 1.." + std::to_string(out.atoms.size()) +
                              " are read)");
    }
    GaussianShell shell;
    shell.l = type == -1 ? 0 : std::abs(type);
    shell.pure = type < -1;
    shell.atom = atom;
    shell.centre = centres != nullptr && centres->size() == 3 * shells
                       ? Vec3d{(*centres)[3 * s], (*centres)[3 * s + 1], (*centres)[3 * s + 2]}
                       : out.atoms[atom].pos_bohr;
    const std::size_t n = static_cast<std::size_t>((*prims)[s]);
    shell.exponents.assign(exps->begin() + at, exps->begin() + at + n);
    shell.coefficients.assign(coefs->begin() + at, coefs->begin() + at + n);
    out.shells.push_back(shell);
    if (type == -1) {  // an SP shell: its p part from the P(S=P) coefficients
      if (sp == nullptr || sp->size() != total) {
        return invalid_argument(file + ": an SP shell without 'P(S=P) Contraction coefficients'");
      }
      GaussianShell p = shell;
      p.l = 1;
      p.coefficients.assign(sp->begin() + at, sp->begin() + at + n);
      out.shells.push_back(std::move(p));
    }
    at += n;
  }
  const int functions = out.function_count();
  if (const auto* nbf = find(records, "Number of basis functions");
      nbf != nullptr && !nbf->empty() && static_cast<int>(nbf->front()) != functions) {
    return invalid_argument(file + ": " + std::to_string(int(nbf->front())) +
                            " basis functions, but its shells make " + std::to_string(functions));
  }
  const auto* alpha_n = find(records, "Number of alpha electrons");
  const auto* beta_n = find(records, "Number of beta electrons");
  const bool unrestricted = find(records, "Beta MO coefficients") != nullptr;
  for (const bool beta : {false, true}) {
    if (beta && !unrestricted) break;
    const std::string spin = beta ? "Beta" : "Alpha";
    const auto* c = find(records, spin + " MO coefficients");
    const auto* e = find(records, spin + " Orbital Energies");
    if (c == nullptr || e == nullptr) {
      return invalid_argument(file + ": no '" + spin + " MO coefficients' and '" + spin +
                              " Orbital Energies' records");
    }
    if (c->size() != e->size() * static_cast<std::size_t>(functions)) {
      return invalid_argument(
          file + ": " + spin + " MO coefficients: " + std::to_string(c->size()) + " values for " +
          std::to_string(e->size()) + " orbitals of " + std::to_string(functions) + " functions");
    }
    const auto* count = beta ? beta_n : alpha_n;
    const int occupied = count != nullptr && !count->empty() ? static_cast<int>(count->front()) : 0;
    for (std::size_t i = 0; i < e->size(); ++i) {
      MolecularOrbital o;
      o.energy = (*e)[i];
      o.beta = beta;
      // Restricted: the alpha orbitals hold both spins.
      o.occupation = static_cast<int>(i) < occupied ? (unrestricted ? 1.0 : 2.0) : 0.0;
      o.coefficients.assign(c->begin() + static_cast<long>(i * functions),
                            c->begin() + static_cast<long>((i + 1) * functions));
      out.orbitals.push_back(std::move(o));
    }
  }
  if (!unrestricted && alpha_n != nullptr && beta_n != nullptr && !alpha_n->empty() &&
      !beta_n->empty() && alpha_n->front() != beta_n->front()) {
    return invalid_argument(file +
                            ": more alpha than beta electrons but no beta orbitals "
                            "(a restricted open-shell wavefunction is not read)");
  }
  if (const auto* d = find(records, "Total SCF Density")) {
    const std::size_t packed = static_cast<std::size_t>(functions) * (functions + 1) / 2;
    if (d->size() != packed) {
      return invalid_argument(file + ": Total SCF Density has " + std::to_string(d->size()) +
                              " values, expected " + std::to_string(packed));
    }
    out.total_density = *d;
  }
  return out;
}

StatusOr<Wavefunction> read_fchk_file(const std::string& path) {
  HVC_ASSIGN_OR_RETURN(auto src, TextSource::open_file(path));
  return read_fchk(*src);
}

StatusOr<Wavefunction> read_fchk_text(std::string text, const std::string& name) {
  auto src = TextSource::from_string(std::move(text), name);
  return read_fchk(*src);
}

}  // namespace hvc
