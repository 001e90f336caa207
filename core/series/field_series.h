// A time series of molecular fields along a reaction path: frames of (density, ESP, atoms),
// each at a reaction coordinate. Scene time t in [0, 1] runs from the first frame to the last;
// sampling at any t interpolates linearly between the two neighbouring frames, fields and atom
// positions alike. All frames share one grid and one atom list (checked at creation).
#pragma once

#include <string>
#include <vector>

#include "core/chem/molecule.h"
#include "core/field/cube_io.h"
#include "core/field/scalar_field.h"

namespace hvc {

struct SeriesFrame {
  std::string name;
  std::string label;
  double reaction_coordinate = 0.0;
  double energy_hartree = 0.0;
  ScalarField density;  // e/bohr^3
  ScalarField esp;      // hartree/e
  std::vector<Atom> atoms;
};

// Linear interpolation weights between two frames: value = (1 - weight) * lo + weight * hi.
struct FrameBracket {
  int lo = 0, hi = 0;
  double weight = 0.0;
};

class FieldSeries {
 public:
  // Validates: at least one frame, strictly increasing coordinates, one grid and one atom list
  // (same count and elements) for every field of every frame.
  static StatusOr<FieldSeries> create(std::vector<SeriesFrame> frames);
  // Reads a series manifest (proto hvcast.v1.SeriesManifest as JSON) and its cube files.
  static StatusOr<FieldSeries> load_manifest(const std::string& path,
                                             const CubeReadOptions& options = {});

  int frame_count() const { return static_cast<int>(frames_.size()); }
  const SeriesFrame& frame(int index) const { return frames_[static_cast<std::size_t>(index)]; }
  const Grid& grid() const { return frames_.front().density.grid; }
  // Scene time of a frame: its coordinate mapped linearly to [0, 1].
  double time_of_frame(int index) const;

  // t outside [0, 1] (or NaN) is an error naming the time.
  StatusOr<FrameBracket> bracket(double t) const;
  StatusOr<ScalarField> density_at(double t) const;
  StatusOr<ScalarField> esp_at(double t) const;
  StatusOr<std::vector<Atom>> atoms_at(double t) const;

 private:
  std::vector<SeriesFrame> frames_;
};

// Blends two fields on the same grid: (1 - w) a + w b.
ScalarField blend_fields(const ScalarField& a, const ScalarField& b, double w);

}  // namespace hvc
