// A field series made from a bag of files, with no manifest written by hand: what MakeScene runs
// on a client's uploads. Each cube's role (density or ESP), the frames (cubes of one geometry),
// their order and reaction coordinate are guessed by stated rules, and every guess is reported.
// The result names each file by its reference, so that the made manifest loads again
// (FieldSeries::read_inline_manifest).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/field/cube_io.h"
#include "core/series/field_series.h"
#include "core/util/status.h"
#include "hvcast/v1/series.pb.h"

namespace hvc {

// One file as a client gave it.
struct InputFile {
  std::string name;  // how messages name it (the client's file name)
  std::string ref;   // how the made manifest names it: "sha256:HEX", or a scene-folder path
  std::shared_ptr<const std::string> bytes;  // gzip-compressed or plain
};

struct MadeSeries {
  hvcast::v1::SeriesManifest manifest;  // explicit frames naming their files by ref
  std::vector<SeriesFrame> frames;      // read, paired and ordered
  SeriesOptions options;
  bool has_esp = false;              // false: density only (the frames' ESP is zero)
  std::vector<std::string> guesses;  // one sentence per guess
};

// The rules, in order (docs/upload.md):
// - a file that is not a cube but parses as a multi-frame XYZ (angstrom) is the path's geometry;
//   at most one;
// - a cube is an ESP when its title lines name a potential ("potential", "ESP"), a density when
//   they name a density; else by its values: an ESP when it goes negative (below -1e-3 of its
//   largest magnitude), a density when its integral is within 30 % of the atoms' nuclear charge,
//   else an ESP;
// - cubes whose atoms agree (count, elements, positions within 1e-3 bohr) are one frame, which
//   needs one density and at most one ESP; every frame the same atoms (count and elements);
// - the order: the XYZ's, each frame matched to its nearest geometry; else a coordinate the
//   cubes' title lines give ("reaction coordinate = X", "rc = X", "coordinate: X"); else the
//   chain of nearest geometries (mass-weighted, after removing rigid motion) from one end of the
//   path (the farther pair), starting from the end whose file name sorts first;
// - the coordinate: the given one, else the mass-weighted path length.
// Errors name the file: one in no format read here, unreadable cubes (with the line), frames whose
// atoms differ, an ESP with no density, an ESP box that misses its density's atoms, no file.
StatusOr<MadeSeries> make_series_from_files(const std::vector<InputFile>& files,
                                            const CubeReadOptions& options = {});

// The bytes, inflated where they are gzip-compressed; errors name `name`.
StatusOr<std::string> inflate_if_gzip(const std::string& bytes, const std::string& name);

}  // namespace hvc
