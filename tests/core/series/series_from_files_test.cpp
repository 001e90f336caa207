// A series made from a bag of files, as MakeScene gets them: psi4 frames on their own grids with
// names in no particular order, an NWChem density alone, and every way such a bag can be wrong.
#include "core/series/series_from_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/image/image_io.h"
#include "test_support.h"

namespace hvc {
namespace {

const std::vector<std::string> kWaterFrames = {"w-start", "c-early", "b-late", "a-far"};

InputFile file_of(const std::string& path) {
  auto bytes = read_binary_file(path);
  EXPECT_TRUE(bytes.ok()) << path;
  InputFile f;
  f.name = std::filesystem::path(path).filename().string();
  f.ref = "file:" + f.name;
  f.bytes = std::make_shared<const std::string>(bytes->begin(), bytes->end());
  return f;
}

InputFile text_file(const std::string& name, std::string text) {
  return InputFile{name, "file:" + name, std::make_shared<const std::string>(std::move(text))};
}

std::vector<InputFile> water(bool with_xyz) {
  std::vector<InputFile> files;
  const std::string dir = testing::test_data("uploads/psi4-water/");
  for (const auto& name : kWaterFrames) {
    files.push_back(file_of(dir + name + ".esp.cube.gz"));
    files.push_back(file_of(dir + name + ".density.cube.gz"));
  }
  if (with_xyz) files.push_back(file_of(dir + "path.xyz"));
  return files;
}

std::vector<std::string> frame_sources(const MadeSeries& made) {
  std::vector<std::string> out;
  for (const auto& f : made.manifest.frames()) {
    out.push_back(f.density().substr(5, f.density().find('.') - 5));
  }
  return out;
}

bool any_guess_has(const MadeSeries& made, const std::string& text) {
  return std::any_of(made.guesses.begin(), made.guesses.end(),
                     [&](const std::string& g) { return g.find(text) != std::string::npos; });
}

TEST(SeriesFromFiles, PairsPsi4CubesByGeometryAndOrdersThemAlongTheXyzPath) {
  auto made = make_series_from_files(water(true));
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  EXPECT_EQ(frame_sources(*made), kWaterFrames);
  EXPECT_TRUE(made->has_esp);
  ASSERT_EQ(made->frames.size(), 4u);
  for (std::size_t i = 1; i < made->frames.size(); ++i) {
    EXPECT_GT(made->frames[i].reaction_coordinate, made->frames[i - 1].reaction_coordinate);
    EXPECT_FALSE(made->frames[i].density.grid.same_as(made->frames[0].density.grid))
        << "psi4 fits each frame's box: the grids differ";
  }
  EXPECT_TRUE(any_guess_has(*made, "w-start.esp.cube.gz: an ESP, as its title names a potential"));
  EXPECT_TRUE(
      any_guess_has(*made, "w-start.density.cube.gz: a density, as its title names a density"));
  EXPECT_TRUE(any_guess_has(*made, "the order of the geometries in path.xyz"));
  EXPECT_EQ(made->manifest.frames(0).esp(), "file:w-start.esp.cube.gz");
  // The frames make a series (resampled onto one world grid).
  auto series = FieldSeries::create(std::move(made->frames), made->options);
  ASSERT_TRUE(series.ok()) << series.status().to_string();
  EXPECT_EQ(series->frame_count(), 4);
}

TEST(SeriesFromFiles, WithoutAnXyzTheNearestGeometryChainRunsFromTheEndWhoseNameSortsFirst) {
  auto made = make_series_from_files(water(false));
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  const std::vector<std::string> reversed(kWaterFrames.rbegin(), kWaterFrames.rend());
  EXPECT_EQ(frame_sources(*made), reversed) << "a-far and w-start are the ends; a-far sorts first";
  EXPECT_TRUE(any_guess_has(*made, "the chain of nearest geometries from a-far"));
  EXPECT_TRUE(any_guess_has(*made, "mass-weighted path length"));
}

TEST(SeriesFromFiles, AnNwchemDensityAloneIsOneFrameWithoutColour) {
  auto made =
      make_series_from_files({file_of(testing::test_data("uploads/nwchem-hf/hf-total.cube"))});
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  ASSERT_EQ(made->frames.size(), 1u);
  EXPECT_FALSE(made->has_esp);
  EXPECT_TRUE(made->manifest.frames(0).esp().empty());
  EXPECT_TRUE(any_guess_has(*made, "integrates to")) << "NWChem's title names no density";
  EXPECT_TRUE(any_guess_has(*made, "no ESP"));
  const auto esp = made->frames[0].esp.stats();
  EXPECT_EQ(esp.min, 0.0);
  EXPECT_EQ(esp.max, 0.0);
}

TEST(SeriesFromFiles, ACoordinateInTheTitlesOrdersTheFrames) {
  std::vector<InputFile> files;
  const std::vector<double> rc = {3.0, 1.0, 2.0, 4.0};
  for (std::size_t i = 0; i < kWaterFrames.size(); ++i) {
    auto bytes = read_binary_file(
        testing::test_data("uploads/psi4-water/" + kWaterFrames[i] + ".density.cube.gz"));
    auto text = inflate_if_gzip(std::string(bytes->begin(), bytes->end()), "x");
    auto cube = read_cube_text(*text, kWaterFrames[i]);
    ASSERT_TRUE(cube.ok());
    cube->comment2 = "density, reaction coordinate = " + std::to_string(rc[i]);
    files.push_back(text_file(kWaterFrames[i] + ".cube", write_cube_text(*cube)));
  }
  auto made = make_series_from_files(files);
  ASSERT_TRUE(made.ok()) << made.status().to_string();
  EXPECT_EQ(frame_sources(*made),
            (std::vector<std::string>{"c-early", "b-late", "w-start", "a-far"}));
  EXPECT_DOUBLE_EQ(made->frames[0].reaction_coordinate, 1.0);
  EXPECT_FALSE(made->has_esp);
}

void expect_refused(const std::vector<InputFile>& files, const std::vector<std::string>& named) {
  auto made = make_series_from_files(files);
  ASSERT_FALSE(made.ok());
  for (const auto& n : named) {
    EXPECT_NE(made.status().message().find(n), std::string::npos)
        << made.status().message() << " should name " << n;
  }
}

TEST(SeriesFromFiles, BadBagsAreRefusedNamingTheFile) {
  expect_refused({}, {"no files"});
  expect_refused({text_file("notes.txt", "hello\nworld\n")}, {"notes.txt", "neither a cube"});
  auto mixed = water(false);
  mixed.push_back(file_of(testing::test_data("uploads/nwchem-hf/hf-total.cube")));
  expect_refused(mixed, {"hf-total.cube", "atoms"});
  auto esp_only = water(false);
  esp_only.erase(
      std::remove_if(esp_only.begin(), esp_only.end(),
                     [](const InputFile& f) { return f.name == "b-late.density.cube.gz"; }),
      esp_only.end());
  expect_refused(esp_only, {"b-late.esp.cube.gz", "no density"});
  auto twice = water(false);
  auto copy = twice[1];
  copy.name = "copy.density.cube.gz";
  twice.push_back(copy);
  expect_refused(twice, {"copy.density.cube.gz", "same geometry"});
  auto truncated = file_of(testing::test_data("uploads/psi4-water/a-far.density.cube.gz"));
  truncated.bytes = std::make_shared<const std::string>(truncated.bytes->substr(0, 3000));
  expect_refused({truncated}, {"a-far.density.cube.gz", "gzip"});
  // A cube cut off in its data: the cube reader names the line.
  auto cut_bytes = read_binary_file(testing::test_data("uploads/nwchem-hf/hf-total.cube"));
  std::string cut(cut_bytes->begin(), cut_bytes->end());
  expect_refused({text_file("cut.cube", cut.substr(0, cut.size() / 2))}, {"cut.cube"});
  expect_refused({file_of(testing::test_data("uploads/psi4-water/path.xyz"))}, {"no cube"});
}

TEST(SeriesFromFiles, AnEspWhoseBoxMissesItsDensitysAtomsIsRefused) {
  auto files = water(false);
  for (auto& f : files) {
    if (f.name != "a-far.esp.cube.gz") continue;
    auto cube = read_cube_text(*inflate_if_gzip(*f.bytes, f.name), f.name);
    ASSERT_TRUE(cube.ok());
    // The same atoms, the box moved 40 bohr away from them.
    auto moved = Grid::create(cube->grid.dims, cube->grid.origin() + Vec3d{40, 0, 0},
                              cube->grid.axis(0), cube->grid.axis(1), cube->grid.axis(2));
    cube->grid = *moved;
    cube->fields.front().grid = *moved;
    f.bytes = std::make_shared<const std::string>(write_cube_text(*cube));
  }
  expect_refused(files, {"a-far.esp.cube.gz", "misses atoms"});
}

}  // namespace
}  // namespace hvc
