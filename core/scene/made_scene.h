// The scene MakeScene makes for a series made from a client's files: the built-in scene's
// construction tree (the density's isosurface as geometry, the ESP as colour, balls and sticks,
// the lighting volume) with its parameters taken from the data, every choice said in a guess.
#pragma once

#include <string>
#include <vector>

#include "core/series/field_series.h"
#include "core/series/series_from_files.h"
#include "hvcast/v1/scene.pb.h"

namespace hvc {

struct MadeSceneSpec {
  hvcast::v1::Scene spec;  // its series inline (spec.series_manifest), so that it loads again
  std::vector<std::string> guesses;
};

// The defaults (docs/upload.md):
// - the isovalue 0.001 e/bohr^3 (the molecular surface chemists draw), where every frame's
//   density crosses it; else the largest value below every frame's maximum by a factor of 10;
// - the colour range symmetric about zero: the 95th percentile of |ESP| over the voxels whose
//   density lies within a factor of 2 of the isovalue (the surface's neighbourhood), over every
//   frame, rounded up to two significant digits; [-1, 1] where there is no ESP;
// - bonds from the geometry (covalent radii, find_bonds); the probe on the bond whose length
//   changes most along the path (on one frame: the longest), with the sound's reference length
//   its mean length; no probe and no audio where no atoms bond;
// - the framing: the sphere about the atoms' centre through the farthest atom of any frame, plus
//   4 bohr (the 0.001 surface lies 2-3 bohr out from the nuclei).
// `series` is the series made from `made` (aligned: the framing and bonds use its atoms).
MadeSceneSpec make_default_scene(const std::string& name, const MadeSeries& made,
                                 const FieldSeries& series);

}  // namespace hvc
