#include "core/scene/scene.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include "core/data/builtin.h"

#include "test_support.h"

namespace hvc {
namespace {

using hvc::testing::TempDir;

// The built-in scene's JSON with one substitution, written where builtin:hcn-hnc resolves.
std::string builtin_json() {
  std::ifstream in(builtin_data_dir() + "/scenes/hcn-hnc.json");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

StatusOr<Scene> load_json(const std::string& json) {
  TempDir dir;
  return load_scene_file(dir.write("scene.json", json));
}

std::string load_error(const std::string& json) {
  TempDir dir;
  auto s = load_scene_file(dir.write("scene.json", json));
  EXPECT_FALSE(s.ok());
  return s.ok() ? "" : s.status().message();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

TEST(Scene, LoadsTheBuiltInHcnToHncScene) {
  auto s = load_builtin_scene("hcn-hnc");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->nodes.size(), 8u);
  EXPECT_EQ(s->nodes[static_cast<std::size_t>(s->geometry)].id, "surface");
  EXPECT_EQ(s->nodes[static_cast<std::size_t>(s->lighting)].kind, NodeKind::kLightingVolume);
  // Topological order: every input comes before the node that reads it.
  for (std::size_t i = 0; i < s->nodes.size(); ++i)
    for (int in : s->nodes[i].inputs) EXPECT_LT(in, static_cast<int>(i));
  ASSERT_EQ(s->spec.probes_size(), 1);
  EXPECT_EQ(s->spec.probes(0).bond(), "N-C");
  EXPECT_FALSE(load_builtin_scene("water").ok());
}

TEST(Scene, RefusesUnknownFieldsNamingThem) {
  const std::string e =
      load_error(replaced(builtin_json(), "\"isovalue\"", "\"isovalue\": 0.001, \"isolevel\""));
  EXPECT_NE(e.find("isolevel"), std::string::npos) << e;
}

TEST(Scene, RefusesDanglingReferencesNamingNodeAndField) {
  const std::string e =
      load_error(replaced(builtin_json(), "\"input\": \"density\"", "\"input\": \"dens\""));
  EXPECT_NE(e.find("node 'surface': distance_transform.input: 'dens' is not a node"),
            std::string::npos)
      << e;
}

TEST(Scene, RefusesReferencesOfTheWrongKind) {
  const std::string e =
      load_error(replaced(builtin_json(), "\"colour\": \"esp\"", "\"colour\": \"surface\""));
  EXPECT_NE(e.find("node 'tf': transfer_function.colour: 'surface' is a distance_transform node, "
                   "expected a field node"),
            std::string::npos)
      << e;
}

TEST(Scene, RefusesCyclesShowingThePath) {
  std::string json = replaced(builtin_json(), "\"inputs\": [\"balls\", \"sticks\"]",
                              "\"inputs\": [\"balls\", \"loop\"]");
  json = replaced(json, "{\"id\": \"sticks\"",
                  "{\"id\": \"loop\", \"sdf_operation\": {\"op\": \"UNION\", \"inputs\": "
                  "[\"overlay\", \"balls\"]}},\n    {\"id\": \"sticks\"");
  const std::string e = load_error(json);
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  EXPECT_NE(e.find("loop -> overlay -> loop"), std::string::npos) << e;
}

TEST(Scene, RefusesOutOfRangeParameters) {
  EXPECT_NE(load_error(replaced(builtin_json(), "\"radius_scale\": 0.5", "\"radius_scale\": -1"))
                .find("node 'balls': atom_spheres.radius_scale: must be in (0, 5]"),
            std::string::npos);
  EXPECT_NE(load_error(replaced(builtin_json(), "\"colour_min\": -0.05", "\"colour_min\": 0.5"))
                .find("colour_min"),
            std::string::npos);
  EXPECT_NE(load_error(replaced(builtin_json(), "\"direction\": [-0.5, -1.0, -0.7]",
                                "\"direction\": [0, 0, 0]"))
                .find("light.direction: must not be the zero vector"),
            std::string::npos);
}

TEST(Scene, RefusesALookOutOfRangeNamingTheFieldAndItsRange) {
  struct Case {
    const char *from, *to, *message;
  };
  const Case cases[] = {
      {"\"ambient\": 0.35", "\"ambient\": 1.5", "look.shading.ambient must be in [0, 1], is 1.5"},
      {"\"phase_g\": 0.0", "\"phase_g\": 1.0", "look.phase_g must be in [-0.99, 0.99]"},
      {"\"depth_k1\": 1.0", "\"depth_k1\": 0", "look.depth_k1 must be in (0, 100]"},
      {"\"highlight_threshold\": 0.5",
       "\"highlight_threshold\": 0.5, \"highlight_depth_bohr\": 1.5",
       "look.highlight_depth_bohr (the shell is 1 bohr thick) must be in (0, 1]"},
      {"\"colour\": [1.0, 1.0, 1.0]", "\"colour\": [1.0, 1.0]", "light.colour needs 3 numbers"},
      {"\"colour\": [1.0, 1.0, 1.0]", "\"colour\": [1, -1, 1]",
       "light.colour[1] must be in [0, 10]"},
      {"\"shading\": {\"ambient\"",
       "\"near_atoms\": {\"shininess\": 0.5}, \"shading\": {\"ambient\"",
       "look.near_atoms.shininess must be in [1, 1000]"},
  };
  for (const Case& c : cases) {
    const std::string error = load_error(replaced(builtin_json(), c.from, c.to));
    EXPECT_NE(error.find(c.message), std::string::npos) << error;
  }
}

TEST(Scene, ALookThatNamesTheDefaultsRendersAsOneThatNamesNothing) {
  // The built-in scene spells its look out; without it every field keeps the same default.
  auto with = load_json(builtin_json());
  auto without = load_json(replaced(
      builtin_json(),
      "\"look\": {\"shading\": {\"ambient\": 0.35, \"diffuse\": 0.65, \"specular\": 0.35, "
      "\"shininess\": 32},\n           \"depth_k1\": 1.0, \"depth_k2\": 0.6, \"albedo\": 1.0, "
      "\"phase_g\": 0.0,\n           \"highlight_formula\": \"BANDED\", \"highlight_base\": 0.6, "
      "\"highlight_threshold\": 0.5},",
      ""));
  ASSERT_TRUE(with.ok() && without.ok());
  const SceneLook &a = with->look, &b = without->look;
  EXPECT_EQ(a.shading.far.ambient, b.shading.far.ambient);
  EXPECT_EQ(a.shading.far.shininess, b.shading.far.shininess);
  EXPECT_EQ(a.shading.depth_k2, b.shading.depth_k2);
  EXPECT_EQ(a.scattering.albedo, b.scattering.albedo);
  EXPECT_EQ(a.highlight_base, b.highlight_base);
  EXPECT_EQ(a.light_radiance.y, b.light_radiance.y);
}

TEST(Scene, RefusesDuplicateIdsAndEffectsWithoutTheirOutputs) {
  EXPECT_NE(load_error(replaced(builtin_json(), "{\"id\": \"esp\"", "{\"id\": \"density\""))
                .find("used twice"),
            std::string::npos);
  EXPECT_NE(load_error(replaced(builtin_json(), ", \"lighting\": \"light\"", ""))
                .find("outputs.lighting is needed"),
            std::string::npos);
}

TEST(Scene, ResolvesASceneFileSeriesRelativeToIt) {
  TempDir dir;
  const std::string json = replaced(builtin_json(), "builtin:hcn-hnc", "missing/path.json");
  auto s = load_scene_file(dir.write("scene.json", json));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
  EXPECT_NE(s.status().message().find("missing/path.json"), std::string::npos);
}

}  // namespace
}  // namespace hvc
