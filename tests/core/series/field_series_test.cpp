#include "core/series/field_series.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/audio/probe.h"
#include "core/audio/string_voice.h"
#include "core/backend/backend.h"
#include "core/chem/atom_centres.h"
#include "core/chem/elements.h"
#include "core/chem/rigid_fit.h"
#include "core/data/builtin.h"
#include "core/field/sampled_field.h"
#include "core/field/volume_layout.h"
#include "core/scene/scene.h"
#include "core/series/path_maxima.h"
#include "core/series/world_grid.h"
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

// These frames move their atoms on purpose: keep them where they are.
SeriesOptions unaligned() {
  SeriesOptions o;
  o.align_frames = false;
  return o;
}

TEST(FieldSeries, InterpolatesFieldsAndAtomsBetweenNeighbouringFrames) {
  // Coordinates 0, 1, 3: scene time 0.5 lies between frames 1 and 2, a quarter of the way.
  auto s = FieldSeries::create({frame(0, 1.0, 0.0), frame(1, 2.0, 1.0), frame(3, 6.0, 5.0)},
                               unaligned());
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
  auto s = FieldSeries::create({frame(0, 1.0, 0.0), frame(1, 2.0, 1.0), frame(3, 6.0, 5.0)},
                               unaligned());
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

TEST(FieldSeries, RefusesFramesWhoseAtomsDisagree) {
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

// ---- fields as chemists bring them: other grids, other orientations, moving nuclei ----------

// A Gaussian density peak per atom (what a basis set puts at a nucleus), sampled on `grid`.
ScalarField molecule_density(const Grid& grid, const std::vector<Atom>& atoms) {
  return testing::sampled_field(grid, "density", [&](Vec3d p) {
    double v = 0;
    for (const Atom& a : atoms) {
      const Vec3d r = p - a.pos_bohr;
      v += a.z * std::exp(-dot(r, r) / 0.5);
    }
    return v;
  });
}

TEST(FieldSeries, FramesOnDifferentGridsAreResampledOntoOneWorldGridAndSaySo) {
  // One frame as psi4 wrote it (the built-in HCN), the next as another program would: its own
  // box around the geometry, another spacing, in angstrom (a Gaussian-style cube, negative voxel
  // counts), written by hvcast's cube writer and read back.
  TempDir dir;
  auto path = load_builtin_reaction_path();
  ASSERT_TRUE(path.ok());
  const SeriesFrame& hcn = path->frame(0);
  const SeriesFrame& next = path->frame(1);
  auto box = Grid::create({40, 30, 26}, {-5.0, -3.5, -3.0}, {0.3, 0, 0}, {0, 0.3, 0}, {0, 0, 0.3});
  ASSERT_TRUE(box.ok());
  for (const char* kind : {"density", "esp"}) {
    CubeFile cube;
    cube.comment1 = "another program";
    cube.comment2 = kind;
    cube.grid = *box;
    cube.atoms = next.atoms;
    const ScalarField& source = std::string(kind) == "density" ? next.density : next.esp;
    ScalarField resampled = resample_field(source, *box).field;
    cube.fields.push_back(resampled);
    CubeWriteOptions angstrom;
    angstrom.unit = LengthUnit::kAngstrom;
    angstrom.significant_digits = 6;
    ASSERT_TRUE(write_cube_file(dir.file(std::string(kind) + ".cube"), cube, angstrom).ok());
  }
  auto density = read_cube_file(dir.file("density.cube"));
  auto esp = read_cube_file(dir.file("esp.cube"));
  ASSERT_TRUE(density.ok() && esp.ok());
  EXPECT_EQ(density->file_unit, LengthUnit::kAngstrom);
  SeriesFrame other = next;
  other.density = density->fields.front();
  other.density.name = "density";
  other.esp = esp->fields.front();
  other.esp.name = "esp";
  other.atoms = density->atoms;
  auto s = FieldSeries::create({hcn, other});
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_TRUE(s->resampled());
  std::string report;
  for (const auto& line : s->report()) report += line + "\n";
  EXPECT_NE(report.find("world grid"), std::string::npos) << report;
  EXPECT_NE(report.find("0.2500 bohr"), std::string::npos) << "the finest spacing\n" << report;
  EXPECT_NE(report.find("padded"), std::string::npos) << report;
  EXPECT_TRUE(s->frame(0).density.grid.same_as(s->frame(1).esp.grid));
  // The HCN frame keeps its values where its box was (same spacing, origin on the lattice).
  const Atom& n = hcn.atoms[2];
  EXPECT_NEAR(s->frame(0).density.sample_world(n.pos_bohr), hcn.density.sample_world(n.pos_bohr),
              1e-6 * hcn.density.sample_world(n.pos_bohr));
}

TEST(FieldSeries, AFrameTheProgramTurnedAndMovedIsAlignedBack) {
  const auto grid =
      *Grid::create({41, 41, 41}, {-5, -5, -5}, {0.25, 0, 0}, {0, 0.25, 0}, {0, 0, 0.25});
  const std::vector<Atom> atoms = {
      {7, 0, {-1.1, 0.2, 0}}, {6, 0, {1.1, 0, 0.1}}, {1, 0, {2.9, 0.4, 0}}};
  SeriesFrame a;
  a.name = "as computed";
  a.reaction_coordinate = 0;
  a.atoms = atoms;
  a.density = molecule_density(grid, atoms);
  a.esp = a.density;
  a.esp.name = "esp";
  // The same geometry turned 40 degrees about z and moved, as a program reorienting it would
  // write it: its own box, its own atoms.
  const double c = std::cos(40 * M_PI / 180), sn = std::sin(40 * M_PI / 180);
  RigidMotion turn;
  turn.rotation = mat3_from_columns(Vec3d{c, sn, 0}, Vec3d{-sn, c, 0}, Vec3d{0, 0, 1});
  turn.translation = {0.7, -0.4, 0.3};
  SeriesFrame b = a;
  b.name = "reoriented";
  b.reaction_coordinate = 1;
  for (Atom& at : b.atoms) at.pos_bohr = turn.apply(at.pos_bohr);
  b.density = molecule_density(grid, b.atoms);
  b.esp = b.density;
  b.esp.name = "esp";
  auto s = FieldSeries::create({a, b});
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  ASSERT_FALSE(s->report().empty());
  EXPECT_NE(s->report().front().find("turned 40.000 deg"), std::string::npos)
      << s->report().front();
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    EXPECT_NEAR(length(s->frame(0).atoms[i].pos_bohr - s->frame(1).atoms[i].pos_bohr), 0.0, 1e-9)
        << i;
  }
  // Half way the molecule is where both frames have it: one peak per atom, no jump.
  auto mid = s->density_at(0.5, TimeInterpolation::kCrossfade);
  ASSERT_TRUE(mid.ok());
  AtomCentreOptions options;
  options.min_density = 0.3;
  const auto maxima = find_density_maxima(*mid, options);
  ASSERT_EQ(maxima.size(), atoms.size());
  for (const Atom& at : s->frame(1).atoms) {
    double nearest = 1e9;
    for (const auto& m : maxima) nearest = std::min(nearest, length(m.pos_bohr - at.pos_bohr));
    EXPECT_LT(nearest, 0.05);
  }
}

TEST(FieldSeries, KeepFrameOrientationLeavesFramesAsTheirProgramWroteThem) {
  SeriesOptions keep;
  keep.align_frames = false;
  auto s = FieldSeries::create({frame(0, 1.0, 0.0), frame(1, 2.0, 1.0)}, keep);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->report().empty());
  EXPECT_DOUBLE_EQ(s->frame(1).atoms[0].pos_bohr.x, 1.0);
  auto aligned = FieldSeries::create({frame(0, 1.0, 0.0), frame(1, 2.0, 1.0)});
  ASSERT_TRUE(aligned.ok());
  EXPECT_NEAR(aligned->frame(0).atoms[0].pos_bohr.x, aligned->frame(1).atoms[0].pos_bohr.x, 1e-9)
      << "a pure shift is removed";
}

TEST(FieldSeries, MotionCompensationKeepsOneDensityMaximumPerAtomAlongTheBuiltInPath) {
  auto s = load_builtin_reaction_path();
  ASSERT_TRUE(s.ok());
  const auto warped = *maxima_along_path(*s, TimeInterpolation::kMotionCompensated);
  EXPECT_EQ(warped.heavy_wrong, 0) << "C and N: exactly one maximum each, at every sampled t";
  EXPECT_LT(warped.worst_heavy_bohr, 0.15);
  EXPECT_EQ(warped.ghosts, 0) << "no maximum away from every atom";
  EXPECT_EQ(warped.hydrogen_missing, 0) << "the hydrogen's small peak survives the warp";
  EXPECT_LT(warped.worst_hydrogen_bohr, 0.25);
  // Trilinear lookups flatten the hydrogen's peak, which sits on its neighbour's slope one voxel
  // out at 0.25 bohr, at a few sampled times (docs/scene.md gives the figures).
  const auto linear = *maxima_along_path(*s, TimeInterpolation::kMotionCompensatedLinear);
  EXPECT_EQ(linear.ghosts, 0);
  EXPECT_EQ(linear.heavy_wrong, 0);
  EXPECT_LE(linear.hydrogen_missing, 3);
  // The baseline knob shows what motion compensation removes.
  const auto faded = *maxima_along_path(*s, TimeInterpolation::kCrossfade);
  EXPECT_GT(faded.ghosts + faded.hydrogen_missing, warped.ghosts + warped.hydrogen_missing);
  std::printf(
      "maxima along the path (101 t): motion-compensated %d ghosts, H missing %d, worst "
      "heavy %.3f H %.3f bohr; crossfade %d ghosts, H missing %d\n",
      warped.ghosts, warped.hydrogen_missing, warped.worst_heavy_bohr, warped.worst_hydrogen_bohr,
      faded.ghosts, faded.hydrogen_missing);
}

TEST(FieldSeries, TheProbePitchAlongThePathHasNoJumps) {
  auto scene = load_builtin_scene("hcn-hnc");
  ASSERT_TRUE(scene.ok());
  const ProbeTarget& probe = scene->probes.front();
  double previous = 0, worst_step = 0;
  for (int i = 0; i <= 1000; ++i) {
    const auto atoms = scene->series->atoms_at(i / 1000.0);
    const auto m = measure_probe(probe, *atoms, scene->atom_radius_scale);
    ASSERT_TRUE(m.ok());
    const double f = *pitch_for_length(scene->sound, m->length_bohr);
    if (i > 0) worst_step = std::max(worst_step, std::fabs(f - previous));
    previous = f;
  }
  // Over 0.001 of the path the pitch moves by well under a semitone (6 % at ~200 Hz).
  EXPECT_LT(worst_step, 2.0) << "Hz between neighbouring samples";
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

// The first three frames of the built-in path, copied as a user would bring them.
std::string copy_three_frames(const TempDir& dir) {
  namespace fs = std::filesystem;
  const fs::path data = fs::path(builtin_reaction_path_manifest()).parent_path();
  fs::create_directories(dir.file("cubes"));
  for (const char* stem : {"frame00-hcn", "frame01-scan160", "frame02-scan140"}) {
    for (const char* kind : {".density.cube.gz", ".esp.cube.gz"}) {
      fs::copy_file(data / (std::string(stem) + kind),
                    fs::path(dir.file("cubes")) / (std::string(stem) + kind));
    }
  }
  return dir.file("cubes");
}

TEST(SeriesManifest, FramesCanBeNamedByPatternsInPathOrder) {
  TempDir dir;
  copy_three_frames(dir);
  auto s = FieldSeries::load_manifest(dir.write("m.json", R"({
      "density_files": "cubes/*.density.cube.gz", "esp_files": "cubes/*.esp.cube.gz"})"));
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  ASSERT_EQ(s->frame_count(), 3);
  EXPECT_EQ(s->frame(0).name, "frame00-hcn") << "the file name up to its first dot";
  EXPECT_DOUBLE_EQ(s->time_of_frame(1), 0.5) << "the frame order, evenly spaced";
}

TEST(SeriesManifest, TheCoordinateCanComeFromTheGeometriesOrATableColumn) {
  TempDir dir;
  copy_three_frames(dir);
  auto by_path = FieldSeries::load_manifest(dir.write("p.json", R"({
      "density_files": "cubes/*.density.cube.gz", "esp_files": "cubes/*.esp.cube.gz",
      "coordinate_source": "PATH_LENGTH"})"));
  ASSERT_TRUE(by_path.ok()) << by_path.status().to_string();
  EXPECT_DOUBLE_EQ(by_path->frame(0).reaction_coordinate, 0.0);
  EXPECT_GT(by_path->frame(1).reaction_coordinate, 0.1) << "amu^1/2 bohr along the path";
  EXPECT_GT(by_path->frame(2).reaction_coordinate, by_path->frame(1).reaction_coordinate);

  dir.write("irc.dat", "# step  coordinate  energy\n0 0.0 -93.4\n1 0.25 -93.39\n\n2 1.0 -93.37\n");
  auto by_table = FieldSeries::load_manifest(dir.write("t.json", R"({
      "density_files": "cubes/*.density.cube.gz", "esp_files": "cubes/*.esp.cube.gz",
      "coordinate_source": "TABLE_COLUMN", "coordinate_table": "irc.dat",
      "coordinate_column": 1})"));
  ASSERT_TRUE(by_table.ok()) << by_table.status().to_string();
  EXPECT_DOUBLE_EQ(by_table->time_of_frame(1), 0.25);
}

TEST(SeriesManifest, PatternMistakesAreErrorsNamingThem) {
  TempDir dir;
  copy_three_frames(dir);
  auto none = FieldSeries::load_manifest(dir.write("a.json", R"({
      "density_files": "cubes/*.dens", "esp_files": "cubes/*.esp.cube.gz"})"));
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("'cubes/*.dens' matches no file"), std::string::npos)
      << none.status().message();
  auto uneven = FieldSeries::load_manifest(dir.write("b.json", R"({
      "density_files": "cubes/frame0[01]*.density.cube.gz", "esp_files": "cubes/*.esp.cube.gz"})"));
  ASSERT_FALSE(uneven.ok());
  EXPECT_NE(uneven.status().message().find("matches 2 files, esp_files 3"), std::string::npos)
      << uneven.status().message();
  dir.write("short.dat", "0 0\n1 1\n");
  auto rows = FieldSeries::load_manifest(dir.write("c.json", R"({
      "density_files": "cubes/*.density.cube.gz", "esp_files": "cubes/*.esp.cube.gz",
      "coordinate_source": "TABLE_COLUMN", "coordinate_table": "short.dat"})"));
  ASSERT_FALSE(rows.ok());
  EXPECT_NE(rows.status().message().find("2 rows for 3 frames"), std::string::npos)
      << rows.status().message();
  dir.write("words.dat", "0 a\n1 b\n2 c\n");
  auto words = FieldSeries::load_manifest(dir.write("d.json", R"({
      "density_files": "cubes/*.density.cube.gz", "esp_files": "cubes/*.esp.cube.gz",
      "coordinate_source": "TABLE_COLUMN", "coordinate_table": "words.dat",
      "coordinate_column": 1})"));
  ASSERT_FALSE(words.ok());
  EXPECT_NE(words.status().message().find("words.dat:1: 'a' is not a number"), std::string::npos)
      << words.status().message();
  auto both = FieldSeries::load_manifest(dir.write("e.json", R"({
      "frames": [{"density": "x", "esp": "y"}], "density_files": "cubes/*.density.cube.gz",
      "esp_files": "cubes/*.esp.cube.gz"})"));
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.status().message().find("not both"), std::string::npos);
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

// Writes frame `stem` of the built-in path to dir/cubes as density and ESP cubes whose atom lists
// are `atoms` (none, dummies, or the file's own).
void write_frame(const TempDir& dir, const SeriesFrame& f, const std::string& stem,
                 const std::vector<Atom>& atoms) {
  std::filesystem::create_directories(dir.file("cubes"));
  for (const ScalarField* field : {&f.density, &f.esp}) {
    CubeFile cube;
    cube.comment1 = stem;
    cube.comment2 = field->name;
    cube.grid = field->grid;
    cube.atoms = atoms;
    cube.fields = {*field};
    CubeWriteOptions six;
    six.significant_digits = 6;
    ASSERT_TRUE(
        write_cube_file(dir.file("cubes/" + stem + "." + field->name + ".cube"), cube, six).ok());
  }
}

std::string pattern_manifest(const TempDir& dir, const std::string& extra) {
  return dir.write("m.json", R"({"density_files": "cubes/*.density.cube",
                                 "esp_files": "cubes/*.esp.cube")" +
                                 extra + "}");
}

TEST(SeriesAtoms, CubesWithoutAtomsTakeTheDensitysMaximaAsAtomsOfUnknownElement) {
  auto contents = FieldSeries::read_manifest(builtin_reaction_path_manifest());
  ASSERT_TRUE(contents.ok());
  TempDir dir;
  for (int f = 0; f < 3; ++f) write_frame(dir, contents->frames[f], "f" + std::to_string(f), {});
  auto s = FieldSeries::load_manifest(pattern_manifest(dir, ""));
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  ASSERT_EQ(s->frame(0).atoms.size(), 3u) << "C, N and H, found in the density";
  for (const Atom& a : s->frame(1).atoms) EXPECT_EQ(a.z, 0);
  EXPECT_NE(s->report().front().find("3 density maxima stand for them"), std::string::npos)
      << s->report().front();
  // The same atom stays the same atom from frame to frame (matched by position).
  const auto at = [&](int f, int a) { return s->frame(f).atoms[a].pos_bohr; };
  for (int a = 0; a < 3; ++a) EXPECT_LT(length(at(1, a) - at(0, a)), 1.0) << a;
  EXPECT_TRUE(s->atoms_at(0.25).ok());
}

TEST(SeriesAtoms, FromDensityMovesTheFilesAtomsToTheirMaximaAndSaysWhichItCouldNotResolve) {
  auto contents = FieldSeries::read_manifest(builtin_reaction_path_manifest());
  ASSERT_TRUE(contents.ok());
  TempDir dir;
  const SeriesFrame& hcn = contents->frames[0];
  write_frame(dir, hcn, "f0", hcn.atoms);
  // A frame whose density has lost its hydrogen's peak (flattened where the H is): the file
  // still states the H.
  SeriesFrame flat = contents->frames[1];
  const Vec3d h = flat.atoms[0].pos_bohr;
  const GridDims d = flat.density.grid.dims;
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i < d.nx; ++i)
        if (length(flat.density.grid.world_from_voxel(i, j, k) - h) < 0.9)
          flat.density.at(i, j, k) = 0.01;
  write_frame(dir, flat, "f1", flat.atoms);
  auto s = FieldSeries::load_manifest(pattern_manifest(dir, R"(, "atom_source": "FROM_DENSITY")"));
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  std::string report;
  for (const auto& line : s->report()) report += line + "\n";
  EXPECT_NE(report.find("atoms moved to the maxima"), std::string::npos) << report;
  EXPECT_NE(report.find("atom 0 (H) has no maximum within 0.6 bohr, its file position kept"),
            std::string::npos)
      << report;
}

TEST(SeriesAtoms, EveryFrameReportsHowFarTheDensitysMaximaLieFromTheFilesAtoms) {
  auto s = load_builtin_reaction_path();
  ASSERT_TRUE(s.ok());
  int lines = 0;
  for (const auto& line : s->report()) {
    if (line.find("the density's maxima lie within") != std::string::npos) ++lines;
  }
  EXPECT_EQ(lines, s->frame_count());
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

// The isosurface's signed distance at two nearby times, on the CPU backend's EDT.
std::vector<float> isosurface_sdf(const FieldSeries& s, double t, Backend& backend) {
  const auto density = s.density_at(t);
  EXPECT_TRUE(density.ok());
  std::vector<float> field(density->values.begin(), density->values.end()), sdf;
  DistanceTransformSettings settings;
  settings.seeds.isovalue = 0.001f;
  EXPECT_TRUE(backend.signed_distance(volume_layout(density->grid), field, settings, sdf).ok());
  return sdf;
}

TEST(FieldSeries, TheIsosurfaceMovesContinuouslyAcrossFramesAndBetweenThem) {
  auto s = load_builtin_reaction_path();
  ASSERT_TRUE(s.ok());
  auto cpu = make_cpu_backend();
  // The mean change of the surface's signed distance within a bohr of it, from t to t + dt (the
  // largest single voxel's is the EDT's sub-voxel seeding noise, about 0.1 bohr at any dt).
  auto moved = [&](double t, double dt) {
    const auto a = isosurface_sdf(*s, t, *cpu), b = isosurface_sdf(*s, t + dt, *cpu);
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (std::fabs(a[i]) < 1.0) {
        sum += std::fabs(a[i] - b[i]);
        ++n;
      }
    }
    return n ? sum / n : 0.0;
  };
  // Inside a frame interval, and across frames 5 and 9 (t = 0.556, 0.889): a surface that moves
  // continuously moves about a quarter as far in a quarter of the time; a jump would not shrink.
  for (const double t : {0.30, 0.554, 0.887}) {
    const double full = moved(t, 0.004), quarter = moved(t, 0.001);
    std::printf("t %.3f: the surface moved %.4f bohr in 0.004, %.4f in 0.001\n", t, full, quarter);
    EXPECT_LT(full, 0.05) << t;
    EXPECT_LT(quarter, 0.4 * full + 0.0005) << t;
  }
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

TEST(SeriesManifest, TheCoordinateCanComeFromAnXyzTrajectory) {
  TempDir dir;
  copy_three_frames(dir);
  auto contents = FieldSeries::read_manifest(builtin_reaction_path_manifest());
  ASSERT_TRUE(contents.ok());
  std::string xyz;
  for (int f = 0; f < 3; ++f) {
    const auto& atoms = contents->frames[f].atoms;
    xyz += std::to_string(atoms.size()) + "\nframe " + std::to_string(f) + "\n";
    for (const Atom& a : atoms) {
      char line[160];
      const Vec3d p = a.pos_bohr * (1.0 / kBohrPerAngstrom);
      std::snprintf(line, sizeof line, "%s %.10f %.10f %.10f\n",
                    std::string(element_symbol(a.z)).c_str(), p.x, p.y, p.z);
      xyz += line;
    }
  }
  dir.write("path.xyz", xyz);
  const std::string patterns =
      R"("density_files": "cubes/*.density.cube.gz", "esp_files": "cubes/*.esp.cube.gz")";
  auto from_xyz = FieldSeries::load_manifest(dir.write(
      "x.json", "{" + patterns +
                    R"(, "coordinate_source": "XYZ_PATH_LENGTH", "coordinate_xyz": "path.xyz"})"));
  ASSERT_TRUE(from_xyz.ok()) << from_xyz.status().to_string();
  auto from_cubes = FieldSeries::load_manifest(
      dir.write("c.json", "{" + patterns + R"(, "coordinate_source": "PATH_LENGTH"})"));
  ASSERT_TRUE(from_cubes.ok());
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(from_xyz->frame(f).reaction_coordinate, from_cubes->frame(f).reaction_coordinate,
                1e-6);
  }
  dir.write("short.xyz", xyz.substr(0, xyz.find("frame 2") - 2));
  auto short_path = FieldSeries::load_manifest(dir.write(
      "s.json", "{" + patterns +
                    R"(, "coordinate_source": "XYZ_PATH_LENGTH", "coordinate_xyz": "short.xyz"})"));
  ASSERT_FALSE(short_path.ok());
  EXPECT_NE(short_path.status().message().find("holds 2 geometries for 3 frames"),
            std::string::npos)
      << short_path.status().message();
  dir.write("bad.xyz", "1\n\nQq 0 0 0\n");
  auto bad = FieldSeries::load_manifest(dir.write(
      "b.json", "{" + patterns +
                    R"(, "coordinate_source": "XYZ_PATH_LENGTH", "coordinate_xyz": "bad.xyz"})"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.xyz:3: 'Qq' is not an element"), std::string::npos)
      << bad.status().message();
}

}  // namespace
}  // namespace hvc
