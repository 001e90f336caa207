// Audio probes: resolution against the molecule, ray-cast measurement, errors that name the
// probe, and the built-in N-C probe's pitch over the reaction path.
#include "core/audio/probe.h"

#include <gtest/gtest.h>

#include "core/audio/probe_sonifier.h"
#include "core/render/render_support.h"

namespace hvc {
namespace {

std::vector<Atom> water() {
  return {{8, 8, {0, 0, 0}}, {1, 1, {1.43, 1.1, 0}}, {1, 1, {-1.43, 1.1, 0}}};
}

hvcast::v1::Probe bond(const std::string& text) {
  hvcast::v1::Probe p;
  p.set_id("p");
  p.set_bond(text);
  return p;
}

TEST(Probe, BondByElementsOrIndicesResolvesAndAmbiguityIsRefused) {
  auto oh = resolve_probe(bond("0-1"), water());
  ASSERT_TRUE(oh.ok());
  EXPECT_EQ(oh->atom_a, 0);
  EXPECT_EQ(oh->atom_b, 1);
  EXPECT_NE(resolve_probe(bond("O-H"), water()).status().message().find("ambiguous"),
            std::string::npos);
  auto hh = resolve_probe(bond("H-H"), water());
  ASSERT_TRUE(hh.ok());  // one unordered pair
  EXPECT_NE(resolve_probe(bond("N-C"), water()).status().message().find("no such pair"),
            std::string::npos);
  EXPECT_NE(resolve_probe(bond("0-7"), water()).status().message().find("atoms 0..2"),
            std::string::npos);
  EXPECT_NE(resolve_probe(bond("1-1"), water()).status().message().find("itself"),
            std::string::npos);
  EXPECT_NE(resolve_probe(bond("Xx-H"), water()).status().message().find("unknown element"),
            std::string::npos);
  EXPECT_NE(resolve_probe(bond("OH"), water()).status().message().find("A-B"), std::string::npos);
}

TEST(Probe, BondRayCastGivesTheCentreDistanceAndTheSurfaceGap) {
  const auto atoms = water();
  auto p = resolve_probe(bond("0-1"), atoms);
  auto m = measure_probe(*p, atoms, 0.5);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  const double d = length(atoms[1].pos_bohr - atoms[0].pos_bohr);
  EXPECT_NEAR(m->length_bohr, d, 1e-5);
  EXPECT_NEAR(m->surface_gap_bohr, d - atom_sphere_radius(8, 0.5) - atom_sphere_radius(1, 0.5),
              1e-5);
  EXPECT_EQ(m->hit_atom, 1);
}

TEST(Probe, RayProbeMeasuresTheDistanceToTheFirstSphereOrFailsWhenItMisses) {
  const auto atoms = water();
  hvcast::v1::Probe spec;
  spec.set_id("r");
  for (double v : {0.0, 0.0, 10.0}) spec.mutable_ray()->add_origin(v);
  for (double v : {0.0, 0.0, -2.0}) spec.mutable_ray()->add_direction(v);
  auto p = resolve_probe(spec, atoms);
  ASSERT_TRUE(p.ok());
  auto m = measure_probe(*p, atoms, 0.5);
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->length_bohr, 10.0 - atom_sphere_radius(8, 0.5), 1e-5);
  spec.mutable_ray()->set_direction(2, 2.0);  // away from the molecule
  auto miss = measure_probe(*resolve_probe(spec, atoms), atoms, 0.5);
  EXPECT_FALSE(miss.ok());
  EXPECT_NE(miss.status().message().find("'r'"), std::string::npos);
  spec.mutable_ray()->set_direction(2, 0.0);
  spec.mutable_ray()->set_direction(0, 0.0);
  EXPECT_FALSE(resolve_probe(spec, atoms).ok());  // zero direction
}

TEST(Probe, BondRayBlockedByAThirdAtomIsAnError) {
  const std::vector<Atom> line{{6, 6, {0, 0, 0}}, {6, 6, {2.5, 0, 0}}, {8, 8, {5, 0, 0}}};
  auto p = resolve_probe(bond("0-2"), line);
  ASSERT_TRUE(p.ok());
  auto m = measure_probe(*p, line, 0.5);
  EXPECT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("lies between"), std::string::npos);
}

TEST(Probe, BuiltInNcBondPitchFallsWhereTheBondLengthensAlongThePath) {
  auto scene = testing::builtin_scene();
  const ProbeTarget* nc = scene->find_probe("nc-bond");
  ASSERT_NE(nc, nullptr);
  auto atoms0 = scene->series->atoms_at(0.0);
  EXPECT_EQ((*atoms0)[static_cast<std::size_t>(nc->atom_a)].z, 7);
  EXPECT_EQ((*atoms0)[static_cast<std::size_t>(nc->atom_b)].z, 6);
  std::vector<std::pair<double, double>> length_pitch;
  for (int step = 0; step <= 20; ++step) {
    // Integer steps: summing 0.05 twenty times passes 1.0, outside the series' time range.
    auto atoms = scene->series->atoms_at(step / 20.0);
    ASSERT_TRUE(atoms.ok()) << atoms.status().message();
    auto m = measure_probe(*nc, *atoms, scene->atom_radius_scale);
    ASSERT_TRUE(m.ok());
    length_pitch.emplace_back(m->length_bohr, *pitch_for_length(scene->sound, m->length_bohr));
  }
  double lo = 1e9, hi = 0;
  for (const auto& a : length_pitch) {
    lo = std::min(lo, a.first);
    hi = std::max(hi, a.first);
    for (const auto& b : length_pitch) {
      if (a.first < b.first - 1e-9) {
        EXPECT_GT(a.second, b.second);
      }
    }
  }
  // Clearly audible: the path spans several semitones.
  EXPECT_GT(std::fabs(cents_per_length(scene->sound, lo, hi - lo)), 300.0);
}

TEST(ProbeSonifier, UnmeasurableProbeIsAnErrorNotSilence) {
  auto scene = testing::builtin_scene();
  auto probe = find_or_parse_probe(*scene, "ray:0,0,30:0,0,1");  // points away
  ASSERT_TRUE(probe.ok());
  auto s = ProbeSonifier::create(scene, *probe);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE((*s)->update(0.3).ok());
  EXPECT_FALSE(find_or_parse_probe(*scene, "no-such-probe").ok());
  EXPECT_FALSE((*ProbeSonifier::create(scene, *scene->find_probe("nc-bond")))->update(1.5).ok());
}

TEST(ProbeSonifier, ReplucksOnFrameChangesUnderTheDefaultRule) {
  auto scene = testing::builtin_scene();
  auto s = ProbeSonifier::create(scene, *scene->find_probe("nc-bond"));
  ASSERT_TRUE(s.ok());
  int plucks = 0;
  for (int i = 0; i <= 100; ++i) plucks += (*s)->update(i / 100.0)->plucked ? 1 : 0;
  EXPECT_EQ(plucks, scene->series->frame_count());
}

}  // namespace
}  // namespace hvc
