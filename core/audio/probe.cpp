#include "core/audio/probe.h"

#include <cmath>
#include <cstdio>

#include "core/chem/elements.h"
#include "core/util/cli_args.h"
#include "core/util/numbers.h"

namespace hvc {
namespace {

std::string fmt3(Vec3d v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v.x, v.y, v.z);
  return buf;
}

Status probe_error(const std::string& id, const std::string& what) {
  return invalid_argument("probe " + quote_input(id) + ": " + what);
}

StatusOr<ProbeTarget> resolve_bond(const std::string& id, const std::string& text,
                                   const std::vector<Atom>& atoms) {
  const std::size_t dash = text.find('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 >= text.size()) {
    return probe_error(
        id, "bond " + quote_input(text) + " must read A-B (elements like N-C, or indices)");
  }
  const std::string a = text.substr(0, dash), b = text.substr(dash + 1);
  ProbeTarget t;
  t.id = id;
  const auto ia = parse_integer(a), ib = parse_integer(b);
  if (ia && ib) {
    const long long n = static_cast<long long>(atoms.size());
    if (*ia < 0 || *ia >= n || *ib < 0 || *ib >= n) {
      return probe_error(
          id, "bond " + quote_input(text) + ": the molecule has atoms 0.." + std::to_string(n - 1));
    }
    t.atom_a = static_cast<int>(*ia);
    t.atom_b = static_cast<int>(*ib);
  } else {
    const auto za = atomic_number(a), zb = atomic_number(b);
    if (!za || !zb) return probe_error(id, "bond " + quote_input(text) + ": unknown element");
    int found = 0;
    for (std::size_t i = 0; i < atoms.size(); ++i)
      for (std::size_t j = 0; j < atoms.size(); ++j) {
        if (i == j || atoms[i].z != *za || atoms[j].z != *zb) continue;
        if (*za == *zb && j < i) continue;  // "C-C": each pair once
        ++found;
        t.atom_a = static_cast<int>(i);
        t.atom_b = static_cast<int>(j);
      }
    if (found == 0) return probe_error(id, "bond " + quote_input(text) + ": no such pair of atoms");
    if (found > 1) {
      return probe_error(id, "bond " + quote_input(text) + " is ambiguous (" +
                                 std::to_string(found) +
                                 " pairs); name the atoms by index, e.g. 0-2");
    }
  }
  if (t.atom_a == t.atom_b)
    return probe_error(id, "bond " + quote_input(text) + " pairs an atom with itself");
  return t;
}

}  // namespace

std::string ProbeTarget::describe() const {
  if (is_bond) {
    return "bond atoms " + std::to_string(atom_a) + "-" + std::to_string(atom_b);
  }
  return "ray from " + fmt3(origin) + " along " + fmt3(direction);
}

StatusOr<ProbeTarget> resolve_probe(const hvcast::v1::Probe& spec, const std::vector<Atom>& atoms) {
  if (spec.has_ray()) {
    const auto& o = spec.ray().origin();
    const auto& d = spec.ray().direction();
    if (o.size() != 3 || d.size() != 3) return probe_error(spec.id(), "ray needs 3 + 3 numbers");
    ProbeTarget t;
    t.id = spec.id();
    t.is_bond = false;
    t.origin = {o.Get(0), o.Get(1), o.Get(2)};
    const Vec3d dir{d.Get(0), d.Get(1), d.Get(2)};
    const double len = length(dir);
    if (!(len > 0.0) || !std::isfinite(len)) {
      return probe_error(spec.id(), "ray direction must be finite and non-zero");
    }
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(t.origin[a])) return probe_error(spec.id(), "ray origin must be finite");
    }
    t.direction = dir * (1.0 / len);
    return t;
  }
  if (spec.bond().empty()) return probe_error(spec.id(), "needs a bond or a ray");
  return resolve_bond(spec.id(), spec.bond(), atoms);
}

StatusOr<hvcast::v1::Probe> parse_probe_arg(const std::string& text) {
  hvcast::v1::Probe p;
  if (text.rfind("bond:", 0) == 0) {
    p.set_id("cli-bond");
    p.set_bond(text.substr(5));
    return p;
  }
  if (text.rfind("ray:", 0) == 0) {
    const std::string rest = text.substr(4);
    const std::size_t colon = rest.find(':');
    if (colon == std::string::npos) {
      return invalid_argument("--probe: a ray reads ray:X,Y,Z:DX,DY,DZ");
    }
    HVC_ASSIGN_OR_RETURN(const auto o, parse_vec3_arg("--probe origin", rest.substr(0, colon)));
    HVC_ASSIGN_OR_RETURN(const auto d, parse_vec3_arg("--probe direction", rest.substr(colon + 1)));
    p.set_id("cli-ray");
    for (int a = 0; a < 3; ++a) {
      p.mutable_ray()->add_origin(o[static_cast<std::size_t>(a)]);
      p.mutable_ray()->add_direction(d[static_cast<std::size_t>(a)]);
    }
    return p;
  }
  return invalid_argument(
      "--probe must be a probe id of the scene, bond:A-B or ray:X,Y,Z:DX,DY,DZ;"
      " got '" +
      text + "'");
}

double atom_sphere_radius(int z, double scale) {
  return scale * covalent_radius_angstrom(z) * kBohrPerAngstrom;
}

StatusOr<ProbeMeasurement> measure_probe(const ProbeTarget& probe, const std::vector<Atom>& atoms,
                                         double radius_scale, double epsilon_bohr) {
  const int n = static_cast<int>(atoms.size());
  Vec3d o = probe.origin, dir = probe.direction;
  int skip = -1;  // the atom the bond ray starts in
  double t_end = 1e4;
  if (probe.is_bond) {
    if (probe.atom_a >= n || probe.atom_b >= n) {
      return failed_precondition("probe '" + probe.id + "': atom " +
                                 std::to_string(std::max(probe.atom_a, probe.atom_b)) +
                                 " is missing at this time");
    }
    const Vec3d a = atoms[static_cast<std::size_t>(probe.atom_a)].pos_bohr;
    const Vec3d b = atoms[static_cast<std::size_t>(probe.atom_b)].pos_bohr;
    const double dist = length(b - a);
    if (!(dist > 0.0)) return failed_precondition("probe '" + probe.id + "': atoms coincide");
    o = a;
    dir = (b - a) * (1.0 / dist);
    skip = probe.atom_a;
    t_end = dist;
  }
  // Sphere tracing in double against the analytic spheres: steps by the distance to the
  // nearest sphere, which cannot pass through one.
  auto distance = [&](Vec3d p, int& nearest) {
    double d = INFINITY;
    for (int i = 0; i < n; ++i) {
      if (i == skip) continue;
      const Atom& at = atoms[static_cast<std::size_t>(i)];
      const double di = length(p - at.pos_bohr) - atom_sphere_radius(at.z, radius_scale);
      if (di < d) {
        d = di;
        nearest = i;
      }
    }
    return d;
  };
  ProbeMeasurement m;
  double t = 0.0;
  while (t <= t_end) {
    int nearest = -1;
    const double d = distance(o + dir * t, nearest);
    ++m.steps;
    if (d < epsilon_bohr) {
      m.hit_atom = nearest;
      m.hit_point = o + dir * t;
      break;
    }
    t += d > epsilon_bohr ? d : epsilon_bohr;
  }
  if (m.hit_atom < 0) {
    return failed_precondition("probe '" + probe.id + "': the " +
                               (probe.is_bond ? std::string("bond ray") : std::string("ray")) +
                               " hits no atom sphere");
  }
  if (probe.is_bond) {
    if (m.hit_atom != probe.atom_b) {
      return failed_precondition("probe '" + probe.id + "': atom " + std::to_string(m.hit_atom) +
                                 " lies between atoms " + std::to_string(probe.atom_a) + " and " +
                                 std::to_string(probe.atom_b));
    }
    const Atom& a = atoms[static_cast<std::size_t>(probe.atom_a)];
    const Atom& b = atoms[static_cast<std::size_t>(probe.atom_b)];
    m.length_bohr = t + atom_sphere_radius(b.z, radius_scale);
    m.surface_gap_bohr = t - atom_sphere_radius(a.z, radius_scale);
  } else {
    m.length_bohr = t;
    m.surface_gap_bohr = t;
  }
  return m;
}

}  // namespace hvc
