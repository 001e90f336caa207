#include "core/series/field_series.h"

#include <gtest/gtest.h>

#include "core/data/builtin.h"
#include "test_support.h"

namespace hvc {
namespace {

using hvc::testing::TempDir;

ScalarField constant_field(const Grid& g, double v) {
  ScalarField f;
  f.grid = g;
  f.values.assign(g.dims.count(), v);
  return f;
}

Grid small_grid() { return *Grid::create({2, 3, 4}, {}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}); }

SeriesFrame frame(double coord, double value, double x) {
  SeriesFrame f;
  f.name = "f" + std::to_string(coord);
  f.reaction_coordinate = coord;
  f.density = constant_field(small_grid(), value);
  f.esp = constant_field(small_grid(), -value);
  f.atoms = {{6, 0, {x, 0, 0}}, {7, 0, {x + 2, 0, 0}}};
  return f;
}

TEST(FieldSeries, InterpolatesFieldsAndAtomsBetweenNeighbouringFrames) {
  // Coordinates 0, 1, 3: scene time 0.5 lies between frames 1 and 2, a quarter of the way.
  auto s = FieldSeries::create({frame(0, 1.0, 0.0), frame(1, 2.0, 1.0), frame(3, 6.0, 5.0)});
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_DOUBLE_EQ(s->time_of_frame(1), 1.0 / 3.0);
  auto b = s->bracket(0.5);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->lo, 1);
  EXPECT_EQ(b->hi, 2);
  EXPECT_NEAR(b->weight, 0.25, 1e-12);
  EXPECT_NEAR(s->density_at(0.5)->values[7], 3.0, 1e-12);
  EXPECT_NEAR(s->esp_at(0.5)->values[0], -3.0, 1e-12);
  EXPECT_NEAR(s->atoms_at(0.5)->at(0).pos_bohr.x, 2.0, 1e-12);
}

TEST(FieldSeries, ReproducesEachFrameExactlyAtItsOwnTime) {
  auto s = FieldSeries::create({frame(0, 1.0, 0.0), frame(1, 2.0, 1.0), frame(3, 6.0, 5.0)});
  ASSERT_TRUE(s.ok());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s->density_at(s->time_of_frame(i))->values, s->frame(i).density.values) << i;
  }
}

TEST(FieldSeries, RefusesTimesOutsideZeroToOne) {
  auto s = FieldSeries::create({frame(0, 1.0, 0.0), frame(1, 2.0, 1.0)});
  ASSERT_TRUE(s.ok());
  for (double t : {-0.01, 1.01, double(NAN)}) {
    auto r = s->density_at(t);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
    EXPECT_NE(r.status().message().find("time"), std::string::npos);
  }
}

TEST(FieldSeries, RefusesFramesWhoseGridsOrAtomsDisagree) {
  SeriesFrame other_grid = frame(1, 2.0, 1.0);
  other_grid.esp.grid = *Grid::create({2, 3, 4}, {0.5, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  auto a = FieldSeries::create({frame(0, 1.0, 0.0), other_grid});
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("frame 1"), std::string::npos);
  EXPECT_NE(a.status().message().find("esp grid"), std::string::npos);

  SeriesFrame other_atoms = frame(1, 2.0, 1.0);
  other_atoms.atoms[1].z = 8;
  auto b = FieldSeries::create({frame(0, 1.0, 0.0), other_atoms});
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("atom 1 has Z=8, expected Z=7"), std::string::npos);

  SeriesFrame fewer = frame(1, 2.0, 1.0);
  fewer.atoms.pop_back();
  EXPECT_FALSE(FieldSeries::create({frame(0, 1.0, 0.0), fewer}).ok());
}

TEST(FieldSeries, RefusesCoordinatesThatDoNotIncrease) {
  auto s = FieldSeries::create({frame(1, 1.0, 0.0), frame(1, 2.0, 1.0)});
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("increase strictly"), std::string::npos);
}

TEST(FieldSeries, LoadsTheBuiltInHcnToHncPath) {
  auto s = load_builtin_reaction_path();
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  ASSERT_GE(s->frame_count(), 9);
  EXPECT_EQ(s->frame(0).label, "hcn");
  EXPECT_EQ(s->frame(s->frame_count() - 1).label, "hnc");
  bool has_ts = false;
  for (int i = 0; i < s->frame_count(); ++i) has_ts = has_ts || s->frame(i).label == "ts";
  EXPECT_TRUE(has_ts);
  // The transition state is the highest energy on the path; HNC lies above HCN.
  double top = -1e9;
  std::string top_label;
  for (int i = 0; i < s->frame_count(); ++i) {
    if (s->frame(i).energy_hartree > top) {
      top = s->frame(i).energy_hartree;
      top_label = s->frame(i).label;
    }
  }
  EXPECT_EQ(top_label, "ts");
  EXPECT_GT(s->frame(s->frame_count() - 1).energy_hartree, s->frame(0).energy_hartree);
  // H migrates from C to N: the H-C distance grows, the H-N distance shrinks.
  auto hc = [&](double t) {
    auto a = *s->atoms_at(t);
    return length(a[0].pos_bohr - a[1].pos_bohr);
  };
  EXPECT_LT(hc(0.0), hc(1.0));
  EXPECT_NEAR(hc(0.0), 2.01, 0.05);  // B3LYP C-H in HCN: 1.07 angstrom
}

TEST(FieldSeries, RefusesManifestsWithUnknownKeysOrMissingFiles) {
  TempDir dir;
  auto unknown = FieldSeries::load_manifest(dir.write("m.json", R"({"frames": [], "colour": 1})"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("colour"), std::string::npos);
  auto missing = FieldSeries::load_manifest(dir.write(
      "n.json", R"({"frames": [{"name": "a", "density": "no.cube", "esp": "no.cube"}]})"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  auto empty = FieldSeries::load_manifest(dir.write("e.json", R"({"frames": []})"));
  EXPECT_FALSE(empty.ok());
}

}  // namespace
}  // namespace hvc
