// Audio probes: a measurement on the balls-and-sticks model, heard as pitch. A probe is a bond
// between two atoms ("N-C" by elements where that pair is unique, "0-2" by atom index) or a ray
// in the scene. Its value is found by sphere tracing against the atom spheres (the paper's
// Fig. 4): a bond probe casts from the first atom's centre toward the second and reports the
// centre distance (the hit distance plus the sphere's radius) together with the gap between the
// sphere surfaces; a ray probe reports the distance to the first sphere it hits. Bohr throughout.
#pragma once

#include <string>
#include <vector>

#include "core/chem/molecule.h"
#include "core/util/status.h"
#include "hvcast/v1/scene.pb.h"
#include "kernels/math/vec3.h"

namespace hvc {

struct ProbeTarget {
  std::string id;
  bool is_bond = true;
  int atom_a = -1, atom_b = -1;  // bond
  Vec3d origin{}, direction{};   // ray (direction unit length)
  std::string describe() const;  // "bond N-C (atoms 2-1)", "ray from (..) along (..)"
};

// Resolves a probe spec against the molecule (its atom list; elements do not change along a
// series). Errors name the probe and what is wrong: an unknown element, an ambiguous pair, an
// index out of range, an atom paired with itself, a zero ray direction.
StatusOr<ProbeTarget> resolve_probe(const hvcast::v1::Probe& spec, const std::vector<Atom>& atoms);

// "bond:N-C", "bond:0-2", "ray:X,Y,Z:DX,DY,DZ" as the command line gives a probe.
StatusOr<hvcast::v1::Probe> parse_probe_arg(const std::string& text);

struct ProbeMeasurement {
  double length_bohr = 0.0;       // bond: centre distance; ray: distance to the hit
  double surface_gap_bohr = 0.0;  // bond: distance between the sphere surfaces along the ray
  int hit_atom = -1;
  Vec3d hit_point{};
  int steps = 0;  // sphere-tracing steps taken
};

// The sphere radius of atom z at scale s (scale * covalent radius, bohr).
double atom_sphere_radius(int z, double scale);

// Measures the probe on the molecule at one time. Fails (never NaN or silence) where the probe
// cannot be measured: an atom index missing at this time, the ray missing every sphere, a bond
// ray blocked by a third atom.
StatusOr<ProbeMeasurement> measure_probe(const ProbeTarget& probe, const std::vector<Atom>& atoms,
                                         double radius_scale, double epsilon_bohr = 1e-6);

}  // namespace hvc
