// A time series of molecular fields along a reaction path: frames of (density, ESP, atoms),
// each at a reaction coordinate. Scene time t in [0, 1] runs from the first frame to the last.
// At creation the frames are aligned to each other (the rigid motion each program added is
// removed, core/chem/rigid_fit.h) and, where their grids differ, resampled onto one world grid
// (core/series/world_grid.h); report() says what was done. Between two frames the atoms move
// linearly and the fields are warped to follow them before blending (kernels/field/
// motion_warp.h), or, as the baseline, crossfaded. Every frame has the same atom list (same
// count and elements, in the same order; checked).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/chem/molecule.h"
#include "core/field/cube_io.h"
#include "core/field/scalar_field.h"
#include "hvcast/v1/series.pb.h"
#include "kernels/field/motion_warp.h"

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

enum class TimeInterpolation {
  kMotionCompensated,        // nuclei follow the interpolated atoms, tricubic lookups (default)
  kMotionCompensatedLinear,  // the same warp with trilinear lookups: cheaper, flattens H peaks
  kCrossfade,                // (1 - w) lo + w hi: ghost nuclei where atoms move (the baseline)
};
const char* time_interpolation_name(TimeInterpolation how);

struct SeriesOptions {
  bool align_frames = true;  // remove each frame's rigid motion against its neighbour
  // Points of the world grid, per field; a finer union is coarsened to fit (and reported).
  std::size_t max_world_voxels = std::size_t(16) << 20;
  // Lines the report starts with: what reading the files did (the atoms' source).
  std::vector<std::string> notes;
};

// What a manifest holds: its frames as read (before alignment and resampling) and the options
// it asks for.
struct SeriesManifestContents {
  std::vector<SeriesFrame> frames;
  SeriesOptions options;
};

// What the warp between two frames reads at one time (kernels/field/motion_warp.h), for a
// backend to run: pointers into the plan's own atom lists and into the series' fields, so the
// series must outlive it, and it is not copied.
struct WarpPlan {
  std::vector<Vec3d> interpolated, lo_atoms, hi_atoms;
  WarpBlend blend;

  WarpPlan() = default;
  WarpPlan(const WarpPlan&) = delete;
  WarpPlan& operator=(const WarpPlan&) = delete;
};

class FieldSeries {
 public:
  // Validates: at least one frame, strictly increasing coordinates, one atom list (same count
  // and elements in the same order) for every frame; aligns and resamples as options say.
  static StatusOr<FieldSeries> create(std::vector<SeriesFrame> frames,
                                      const SeriesOptions& options = {});
  // Reads a series manifest (proto hvcast.v1.SeriesManifest as JSON) and its cube files.
  static StatusOr<FieldSeries> load_manifest(const std::string& path,
                                             const CubeReadOptions& options = {});
  static StatusOr<SeriesManifestContents> read_manifest(const std::string& path,
                                                        const CubeReadOptions& options = {});
  // Reads a cube an inline manifest names ("sha256:HEX", a scene-folder name); errors name it.
  using CubeLoader = std::function<StatusOr<CubeFile>(const std::string& name)>;
  // A scene's inline series manifest: frames listed one by one, each file through `load`; a
  // frame without an ESP gets a zero one (density only). `where` begins every message.
  static StatusOr<SeriesManifestContents> read_manifest_frames(
      const hvcast::v1::SeriesManifest& manifest, const std::string& where, const CubeLoader& load);

  int frame_count() const { return static_cast<int>(frames_.size()); }
  const SeriesFrame& frame(int index) const { return frames_[static_cast<std::size_t>(index)]; }
  const Grid& grid() const { return frames_.front().density.grid; }
  // Scene time of a frame: its coordinate mapped linearly to [0, 1].
  double time_of_frame(int index) const;

  // t outside [0, 1] (or NaN) is an error naming the time.
  StatusOr<FrameBracket> bracket(double t) const;
  StatusOr<ScalarField> density_at(
      double t, TimeInterpolation how = TimeInterpolation::kMotionCompensated) const;
  StatusOr<ScalarField> esp_at(double t,
                               TimeInterpolation how = TimeInterpolation::kMotionCompensated) const;
  StatusOr<std::vector<Atom>> atoms_at(double t) const;
  // The warp that makes the field at t, or nullptr where none is needed (at a frame's own time,
  // or by crossfade): the evaluator hands it to the backend (Backend::warp_blend).
  StatusOr<std::unique_ptr<WarpPlan>> warp_plan(double t, TimeInterpolation how,
                                                bool density) const;

  // What creation did, one line each: the rigid motion removed from each frame, the world grid
  // and why, the fields resampled and padded.
  const std::vector<std::string>& report() const { return report_; }
  bool resampled() const { return resampled_; }
  // Bytes of field values held: the frames, and the fields as read where they were resampled.
  std::size_t memory_bytes() const;

 private:
  StatusOr<ScalarField> field_at(double t, TimeInterpolation how, bool density) const;

  std::vector<SeriesFrame> frames_;   // on the world grid
  std::vector<SeriesFrame> sources_;  // as read (aligned), where frames_ were resampled: the
                                      // warp samples these, so a field is interpolated once
  std::vector<std::array<double, 2>> source_far_values_;  // per source: density, esp
  std::vector<std::string> report_;
  bool resampled_ = false;
};

// Runs a warp on this machine's cores (the CPU reference of Backend::warp_blend).
void warp_blend_on_host(const WarpBlend& blend, double* out);

// Blends two fields on the same grid: (1 - w) a + w b.
ScalarField blend_fields(const ScalarField& a, const ScalarField& b, double w);

}  // namespace hvc
