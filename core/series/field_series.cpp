#include "core/series/field_series.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "core/chem/elements.h"
#include "core/chem/rigid_fit.h"
#include "core/series/density_atoms.h"
#include "core/series/manifest_files.h"
#include "core/series/world_grid.h"
#include "core/util/json_message.h"
#include "hvcast/v1/series.pb.h"
#include "kernels/field/motion_warp.h"
#include "kernels/field/tricubic.h"
#include "kernels/field/trilinear.h"

namespace hvc {
namespace {

std::string frame_tag(int index, const SeriesFrame& f) {
  return "frame " + std::to_string(index) + (f.name.empty() ? "" : " ('" + f.name + "')");
}

Status check_atoms_match(const std::vector<Atom>& ref, const std::vector<Atom>& got,
                         const std::string& what) {
  if (ref.size() != got.size()) {
    return invalid_argument(what + " has " + std::to_string(got.size()) + " atoms, expected " +
                            std::to_string(ref.size()));
  }
  for (std::size_t a = 0; a < ref.size(); ++a) {
    if (ref[a].z != got[a].z) {
      return invalid_argument(what + ": atom " + std::to_string(a) +
                              " has Z=" + std::to_string(got[a].z) +
                              ", expected Z=" + std::to_string(ref[a].z));
    }
  }
  return ok_status();
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

void move_grid(Grid& g, const RigidMotion& m) {
  g.geometry.origin = m.apply(g.geometry.origin);
  g.geometry.axes = rotate_columns(m.rotation, g.geometry.axes);
  g.geometry.inverse_axes = inverse(g.geometry.axes);
}

// Aligns each frame to its aligned neighbour toward the middle frame, which keeps its
// orientation: a path of small steps never needs one large fit, and the turn accumulated toward
// either end (the inertia frame a program reorients to turns as the reaction changes the shape)
// is half what it would be from an end, which keeps the union of the boxes small.
Status align_frames(std::vector<SeriesFrame>& frames, std::vector<std::string>& report) {
  const int n = static_cast<int>(frames.size());
  const int middle = n / 2;
  auto align = [&](int i, int reference) -> Status {
    SeriesFrame& f = frames[static_cast<std::size_t>(i)];
    HVC_ASSIGN_OR_RETURN(
        const RigidFit fit,
        fit_rigid_motion(f.atoms, frames[static_cast<std::size_t>(reference)].atoms));
    Vec3d before{}, after{};
    for (const Atom& a : f.atoms) {
      before = before + a.pos_bohr;
      after = after + fit.motion.apply(a.pos_bohr);
    }
    const double moved = length(after - before) / double(std::max<std::size_t>(1, f.atoms.size()));
    if (fit.motion.angle_deg() < 1e-4 && moved < 1e-6) return ok_status();
    for (Atom& a : f.atoms) a.pos_bohr = fit.motion.apply(a.pos_bohr);
    move_grid(f.density.grid, fit.motion);
    move_grid(f.esp.grid, fit.motion);
    report.push_back(frame_tag(i, f) +
                     format(": aligned to frame %.0f, turned %.3f deg, atoms' centre moved "
                            "%.4f bohr",
                            double(reference), fit.motion.angle_deg(), moved) +
                     format(" (mass-weighted RMSD after: %.4f bohr)", fit.rmsd_bohr));
    return ok_status();
  };
  for (int i = middle + 1; i < n; ++i) HVC_RETURN_IF_ERROR(align(i, i - 1));
  for (int i = middle - 1; i >= 0; --i) HVC_RETURN_IF_ERROR(align(i, i + 1));
  return ok_status();
}

bool one_grid(const std::vector<SeriesFrame>& frames) {
  for (const SeriesFrame& f : frames) {
    if (!f.density.grid.same_as(frames.front().density.grid) ||
        !f.esp.grid.same_as(frames.front().density.grid)) {
      return false;
    }
  }
  return true;
}

Status resample_onto_world_grid(std::vector<SeriesFrame>& frames, std::size_t max_voxels,
                                std::vector<std::string>& report) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<const Grid*> grids;
  for (const SeriesFrame& f : frames) {
    grids.push_back(&f.density.grid);
    grids.push_back(&f.esp.grid);
  }
  HVC_ASSIGN_OR_RETURN(const WorldGridChoice world, choose_world_grid(grids, max_voxels));
  const GridDims d = world.grid.dims;
  report.push_back("world grid " + std::to_string(d.nx) + "x" + std::to_string(d.ny) + "x" +
                   std::to_string(d.nz) +
                   format(" at %.4f bohr, the union of every field's box", world.spacing_bohr) +
                   (world.coarsened
                        ? format(" (the finest spacing, %.4f bohr, would pass the bound of "
                                 "%.0f points)",
                                 world.finest_spacing_bohr, double(max_voxels))
                        : ""));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    for (ScalarField* field : {&frames[i].density, &frames[i].esp}) {
      if (field->grid.same_as(world.grid)) continue;
      ResampleResult r = resample_field(*field, world.grid);
      if (r.padded_share > 0) {
        report.push_back(frame_tag(static_cast<int>(i), frames[i]) + " " + field->name +
                         format(": %.2f%% of the world grid lies outside its box, padded with "
                                "%.3g (the mean of its outermost layer)",
                                100.0 * r.padded_share, r.far_value));
      }
      *field = std::move(r.field);
    }
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  report.push_back(format("resampled %.0f fields onto the world grid in %.1f ms",
                          double(2 * frames.size()), ms));
  return ok_status();
}

// The atoms each frame carries, as the manifest's atom_source says, and one report line per frame
// on how far the density's maxima lie from the files' atoms.
Status apply_atom_source(hvcast::v1::SeriesManifest::AtomSource source,
                         std::vector<SeriesFrame>& frames, std::vector<std::string>& notes) {
  using Manifest = hvcast::v1::SeriesManifest;
  std::vector<Atom> previous;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SeriesFrame& f = frames[i];
    const std::string tag = frame_tag(static_cast<int>(i), f);
    if (!states_real_atoms(f.atoms)) {
      if (source == Manifest::FROM_FILES) continue;  // as they are, dummies and all
      if (source == Manifest::FROM_DENSITY) {
        return invalid_argument(tag +
                                ": atom_source FROM_DENSITY takes the elements from the "
                                "files, and this file states no real atoms (use AUTO)");
      }
      HVC_ASSIGN_OR_RETURN(f.atoms, unnamed_atoms_from_density(f.density, previous, tag));
      previous = f.atoms;
      notes.push_back(tag + ": the file states no atoms; " + std::to_string(f.atoms.size()) +
                      " density maxima stand for them (element unknown: no balls or sticks)");
      continue;
    }
    const MatchedAtoms m = match_density_maxima(f.density, f.atoms);
    std::string line = tag + format(
                                 ": the density's maxima lie within %.3f bohr of the file's "
                                 "heavy atoms and %.3f of its hydrogens",
                                 m.worst_heavy_bohr, m.worst_hydrogen_bohr);
    for (int a : m.unresolved) {
      line += "; atom " + std::to_string(a) + " (" + std::string(element_symbol(f.atoms[a].z)) +
              ") has no maximum within 0.6 bohr" +
              (source == Manifest::FROM_DENSITY ? ", its file position kept" : "");
    }
    if (source == Manifest::FROM_DENSITY) {
      f.atoms = m.atoms;
      line += " (atoms moved to the maxima)";
    }
    notes.push_back(line);
  }
  return ok_status();
}

// One frame from its cubes; without an ESP cube (an inline manifest's density-only frame) the
// ESP is zero on the density's grid.
StatusOr<SeriesFrame> frame_from_cubes(CubeFile density, std::optional<CubeFile> esp,
                                       const std::string& where) {
  if (density.values_per_voxel() != 1 || (esp && esp->values_per_voxel() != 1)) {
    return invalid_argument(where + ": density and esp cubes must hold one value per voxel");
  }
  SeriesFrame frame;
  if (esp) HVC_RETURN_IF_ERROR(check_atoms_match(density.atoms, esp->atoms, where + " esp"));
  frame.atoms = density.atoms;
  frame.density = std::move(density.fields.front());
  frame.density.name = "density";
  if (esp) {
    frame.esp = std::move(esp->fields.front());
  } else {
    frame.esp.grid = frame.density.grid;
    frame.esp.values.assign(frame.density.values.size(), 0.0);
  }
  frame.esp.name = "esp";
  return frame;
}

Status check_world_points(const hvcast::v1::SeriesManifest& manifest, const std::string& where,
                          SeriesOptions& options) {
  options.align_frames = !manifest.keep_frame_orientation();
  if (manifest.max_world_points() < 0) {
    return invalid_argument(where + ": max_world_points must be 0 (the default) or more");
  }
  if (manifest.max_world_points() > 0) {
    options.max_world_voxels = static_cast<std::size_t>(manifest.max_world_points());
  }
  return ok_status();
}

}  // namespace

StatusOr<SeriesManifestContents> FieldSeries::read_manifest_frames(
    const hvcast::v1::SeriesManifest& manifest, const std::string& where, const CubeLoader& load) {
  if (!manifest.density_files().empty() || !manifest.esp_files().empty() ||
      !manifest.coordinate_table().empty() || !manifest.coordinate_xyz().empty()) {
    return invalid_argument(where +
                            ": an inline series lists its frames one by one (no file patterns, "
                            "coordinate tables or XYZ files)");
  }
  if (manifest.frames_size() == 0) return invalid_argument(where + ": no frames");
  std::vector<SeriesFrame> frames;
  for (int i = 0; i < manifest.frames_size(); ++i) {
    const auto& entry = manifest.frames(i);
    const std::string at = where + ": frames[" + std::to_string(i) + "]";
    if (entry.density().empty()) return invalid_argument(at + ": 'density' is required");
    HVC_ASSIGN_OR_RETURN(CubeFile density, load(entry.density()));
    std::optional<CubeFile> esp;
    if (!entry.esp().empty()) {
      HVC_ASSIGN_OR_RETURN(esp, load(entry.esp()));
    }
    HVC_ASSIGN_OR_RETURN(SeriesFrame frame,
                         frame_from_cubes(std::move(density), std::move(esp), at));
    frame.name = entry.name();
    frame.label = entry.label();
    frame.reaction_coordinate = entry.reaction_coordinate();
    frame.energy_hartree = entry.energy_hartree();
    frames.push_back(std::move(frame));
  }
  SeriesManifestContents out;
  HVC_RETURN_IF_ERROR(apply_atom_source(manifest.atom_source(), frames, out.options.notes));
  HVC_RETURN_IF_ERROR(check_world_points(manifest, where, out.options));
  out.frames = std::move(frames);
  return out;
}

const char* time_interpolation_name(TimeInterpolation how) {
  switch (how) {
    case TimeInterpolation::kCrossfade:
      return "crossfade";
    case TimeInterpolation::kMotionCompensatedLinear:
      return "motion-comp. linear";
    case TimeInterpolation::kMotionCompensated:
      break;
  }
  return "motion-compensated";
}

void warp_blend_on_host(const WarpBlend& blend, double* out) {
  const GridDims d = blend.dims;
  auto slab = [&](int k0, int k1) {
    for (int k = k0; k < k1; ++k)
      for (int j = 0; j < d.ny; ++j)
        for (int i = 0; i < d.nx; ++i)
          out[voxel_index(d, i, j, k)] = warp_blend_value(blend, i, j, k);
  };
  const int threads =
      std::max(1, std::min<int>(static_cast<int>(std::thread::hardware_concurrency()), d.nz));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(slab, d.nz * t / threads, d.nz * (t + 1) / threads);
  slab(0, d.nz / threads);
  for (auto& th : pool) th.join();
}

ScalarField blend_fields(const ScalarField& a, const ScalarField& b, double w) {
  ScalarField out;
  out.grid = a.grid;
  out.name = a.name;
  out.values.resize(a.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    out.values[i] = a.values[i] + (b.values[i] - a.values[i]) * w;
  }
  return out;
}

StatusOr<FieldSeries> FieldSeries::create(std::vector<SeriesFrame> frames,
                                          const SeriesOptions& options) {
  if (frames.empty()) return invalid_argument("a field series needs at least one frame");
  const SeriesFrame& first = frames.front();
  for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
    const SeriesFrame& f = frames[static_cast<std::size_t>(i)];
    const std::string tag = frame_tag(i, f);
    if (!std::isfinite(f.reaction_coordinate)) {
      return invalid_argument(tag + ": reaction coordinate is not finite");
    }
    if (i > 0 &&
        !(f.reaction_coordinate > frames[static_cast<std::size_t>(i - 1)].reaction_coordinate)) {
      return invalid_argument(tag +
                              ": reaction coordinates must increase strictly along the series");
    }
    for (const ScalarField* field : {&f.density, &f.esp}) {
      const char* kind = field == &f.density ? "density" : "esp";
      if (field->values.size() != field->grid.dims.count() || field->values.empty()) {
        return invalid_argument(tag + ": the " + std::string(kind) +
                                " field is empty or malformed");
      }
    }
    HVC_RETURN_IF_ERROR(check_atoms_match(first.atoms, f.atoms, tag));
  }
  FieldSeries s;
  s.report_ = options.notes;
  if (options.align_frames) HVC_RETURN_IF_ERROR(align_frames(frames, s.report_));
  if (!one_grid(frames)) {
    s.sources_ = frames;
    for (const SeriesFrame& f : frames) {
      s.source_far_values_.push_back({far_value_of(f.density), far_value_of(f.esp)});
    }
    HVC_RETURN_IF_ERROR(resample_onto_world_grid(frames, options.max_world_voxels, s.report_));
    s.resampled_ = true;
  }
  s.frames_ = std::move(frames);
  return s;
}

std::size_t FieldSeries::memory_bytes() const {
  std::size_t values = 0;
  for (const auto* frames : {&frames_, &sources_}) {
    for (const SeriesFrame& f : *frames) values += f.density.values.size() + f.esp.values.size();
  }
  return values * sizeof(double);
}

double FieldSeries::time_of_frame(int index) const {
  if (frames_.size() == 1) return 0.0;
  const double c0 = frames_.front().reaction_coordinate;
  const double c1 = frames_.back().reaction_coordinate;
  return (frames_[static_cast<std::size_t>(index)].reaction_coordinate - c0) / (c1 - c0);
}

StatusOr<FrameBracket> FieldSeries::bracket(double t) const {
  if (!(t >= 0.0 && t <= 1.0)) {
    return out_of_range("time " + std::to_string(t) + " is outside the series' range [0, 1]");
  }
  FrameBracket b;
  const int n = frame_count();
  if (n == 1) return b;
  int hi = 1;
  while (hi < n - 1 && time_of_frame(hi) < t) ++hi;
  const double t0 = time_of_frame(hi - 1), t1 = time_of_frame(hi);
  b.lo = hi - 1;
  b.hi = hi;
  b.weight = std::fmin(1.0, std::fmax(0.0, (t - t0) / (t1 - t0)));
  return b;
}

StatusOr<std::unique_ptr<WarpPlan>> FieldSeries::warp_plan(double t, TimeInterpolation how,
                                                           bool density) const {
  HVC_ASSIGN_OR_RETURN(const FrameBracket b, bracket(t));
  if (how == TimeInterpolation::kCrossfade || b.weight <= 0.0 || b.weight >= 1.0) {
    return std::unique_ptr<WarpPlan>();
  }
  HVC_ASSIGN_OR_RETURN(const std::vector<Atom> atoms, atoms_at(t));
  auto plan = std::make_unique<WarpPlan>();
  for (std::size_t a = 0; a < atoms.size(); ++a) {
    plan->interpolated.push_back(atoms[a].pos_bohr);
    plan->lo_atoms.push_back(frame(b.lo).atoms[a].pos_bohr);
    plan->hi_atoms.push_back(frame(b.hi).atoms[a].pos_bohr);
  }
  const Grid& out = grid();
  WarpBlend& w = plan->blend;
  w.dims = out.dims;
  w.geometry = out.geometry;
  w.interpolated = plan->interpolated.data();
  w.atom_count = static_cast<int>(atoms.size());
  w.weight = b.weight;
  w.linear = how == TimeInterpolation::kMotionCompensatedLinear;
  // The warp reads the fields as they were read, where they were resampled, so each is
  // interpolated once.
  auto frame_of = [&](int f, const std::vector<Vec3d>& frame_atoms) {
    const SeriesFrame& sf = resampled_ ? sources_[static_cast<std::size_t>(f)] : frame(f);
    const ScalarField& field = density ? sf.density : sf.esp;
    WarpFrame wf;
    wf.values = field.values.data();
    wf.dims = field.grid.dims;
    wf.geometry = field.grid.geometry;
    wf.border_continues = field.grid.same_as(out);
    if (!wf.border_continues) {  // a source's far value, found once at creation
      wf.far_value = source_far_values_[static_cast<std::size_t>(f)][density ? 0 : 1];
    }
    wf.atoms = frame_atoms.data();
    return wf;
  };
  w.lo = frame_of(b.lo, plan->lo_atoms);
  w.hi = frame_of(b.hi, plan->hi_atoms);
  return plan;
}

StatusOr<ScalarField> FieldSeries::field_at(double t, TimeInterpolation how, bool density) const {
  HVC_ASSIGN_OR_RETURN(const FrameBracket b, bracket(t));
  const ScalarField& a = density ? frame(b.lo).density : frame(b.lo).esp;
  const ScalarField& c = density ? frame(b.hi).density : frame(b.hi).esp;
  if (b.weight <= 0.0) return a;
  if (b.weight >= 1.0) return c;
  if (how == TimeInterpolation::kCrossfade) return blend_fields(a, c, b.weight);
  HVC_ASSIGN_OR_RETURN(const auto plan, warp_plan(t, how, density));
  ScalarField out;
  out.grid = a.grid;
  out.name = a.name;
  out.values.resize(a.grid.dims.count());
  warp_blend_on_host(plan->blend, out.values.data());
  return out;
}

StatusOr<ScalarField> FieldSeries::density_at(double t, TimeInterpolation how) const {
  return field_at(t, how, true);
}

StatusOr<ScalarField> FieldSeries::esp_at(double t, TimeInterpolation how) const {
  return field_at(t, how, false);
}

StatusOr<std::vector<Atom>> FieldSeries::atoms_at(double t) const {
  HVC_ASSIGN_OR_RETURN(const FrameBracket b, bracket(t));
  std::vector<Atom> atoms = frame(b.lo).atoms;
  const std::vector<Atom>& next = frame(b.hi).atoms;
  for (std::size_t a = 0; a < atoms.size(); ++a) {
    atoms[a].pos_bohr = lerp(atoms[a].pos_bohr, next[a].pos_bohr, b.weight);
  }
  return atoms;
}

StatusOr<FieldSeries> FieldSeries::load_manifest(const std::string& path,
                                                 const CubeReadOptions& options) {
  HVC_ASSIGN_OR_RETURN(SeriesManifestContents contents, read_manifest(path, options));
  auto series = create(std::move(contents.frames), contents.options);
  if (!series.ok()) return series.status().with_context(path);
  return series;
}

StatusOr<SeriesManifestContents> FieldSeries::read_manifest(const std::string& path,
                                                            const CubeReadOptions& options) {
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open the series manifest");
  std::stringstream text;
  text << in.rdbuf();
  hvcast::v1::SeriesManifest manifest;
  HVC_RETURN_IF_ERROR(
      parse_json_message(text.str(), manifest, path + ": not a valid series manifest"));
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  // Each frame's files and facts, listed one by one or matched by the two patterns.
  struct FrameFiles {
    std::string name, label, where;
    double coordinate = 0, energy = 0;
    std::filesystem::path density, esp;
  };
  std::vector<FrameFiles> entries;
  const bool patterns = !manifest.density_files().empty() || !manifest.esp_files().empty();
  if (patterns && manifest.frames_size() > 0) {
    return invalid_argument(path + ": give 'frames' or 'density_files' and 'esp_files', not both");
  }
  for (int i = 0; i < manifest.frames_size(); ++i) {
    const auto& entry = manifest.frames(i);
    const std::string where = path + ": frames[" + std::to_string(i) + "]";
    if (entry.density().empty() || entry.esp().empty()) {
      return invalid_argument(where + ": both 'density' and 'esp' file names are required");
    }
    entries.push_back({entry.name(), entry.label(), where, entry.reaction_coordinate(),
                       entry.energy_hartree(), dir / entry.density(), dir / entry.esp()});
  }
  if (patterns) {
    if (manifest.density_files().empty() || manifest.esp_files().empty()) {
      return invalid_argument(path + ": 'density_files' and 'esp_files' go together");
    }
    auto density_files = match_files(dir, manifest.density_files());
    if (!density_files.ok()) return density_files.status().with_context(path + ": density_files");
    auto esp_files = match_files(dir, manifest.esp_files());
    if (!esp_files.ok()) return esp_files.status().with_context(path + ": esp_files");
    if (density_files->size() != esp_files->size()) {
      return invalid_argument(path + ": density_files matches " +
                              std::to_string(density_files->size()) + " files, esp_files " +
                              std::to_string(esp_files->size()));
    }
    for (std::size_t i = 0; i < density_files->size(); ++i) {
      const auto& d = (*density_files)[i];
      const std::string file = d.filename().string();
      entries.push_back({file.substr(0, file.find('.')), "", path + ": " + file, double(i), 0, d,
                         (*esp_files)[i]});
    }
  } else if (manifest.coordinate_source() !=
             hvcast::v1::SeriesManifest::COORDINATE_SOURCE_UNSPECIFIED) {
    return invalid_argument(path + ": coordinate_source is for frames given by patterns");
  }
  std::vector<SeriesFrame> frames;
  for (const FrameFiles& entry : entries) {
    const std::string& where = entry.where;
    SeriesFrame frame;
    frame.name = entry.name;
    frame.label = entry.label;
    frame.reaction_coordinate = entry.coordinate;
    frame.energy_hartree = entry.energy;
    HVC_ASSIGN_OR_RETURN(CubeFile density, read_cube_file(entry.density.string(), options));
    HVC_ASSIGN_OR_RETURN(CubeFile esp, read_cube_file(entry.esp.string(), options));
    HVC_ASSIGN_OR_RETURN(SeriesFrame read,
                         frame_from_cubes(std::move(density), std::move(esp), where));
    read.name = frame.name;
    read.label = frame.label;
    read.reaction_coordinate = frame.reaction_coordinate;
    read.energy_hartree = frame.energy_hartree;
    frames.push_back(std::move(read));
  }
  std::vector<std::string> notes;
  HVC_RETURN_IF_ERROR(apply_atom_source(manifest.atom_source(), frames, notes));
  if (patterns) {
    std::vector<double> coordinates;
    switch (manifest.coordinate_source()) {
      case hvcast::v1::SeriesManifest::PATH_LENGTH: {
        std::vector<std::vector<Atom>> geometries;
        for (const SeriesFrame& f : frames) geometries.push_back(f.atoms);
        auto c = path_length_coordinates(geometries);
        if (!c.ok()) return c.status().with_context(path + ": coordinate_source PATH_LENGTH");
        coordinates = *c;
        break;
      }
      case hvcast::v1::SeriesManifest::XYZ_PATH_LENGTH: {
        if (manifest.coordinate_xyz().empty()) {
          return invalid_argument(path +
                                  ": coordinate_source XYZ_PATH_LENGTH needs coordinate_xyz");
        }
        HVC_ASSIGN_OR_RETURN(const auto geometries,
                             read_xyz_trajectory(dir / manifest.coordinate_xyz()));
        if (geometries.size() != frames.size()) {
          return invalid_argument(path + ": " + manifest.coordinate_xyz() + " holds " +
                                  std::to_string(geometries.size()) + " geometries for " +
                                  std::to_string(frames.size()) + " frames");
        }
        auto c = path_length_coordinates(geometries);
        if (!c.ok()) return c.status().with_context(path + ": " + manifest.coordinate_xyz());
        coordinates = *c;
        break;
      }
      case hvcast::v1::SeriesManifest::TABLE_COLUMN: {
        if (manifest.coordinate_table().empty()) {
          return invalid_argument(path + ": coordinate_source TABLE_COLUMN needs coordinate_table");
        }
        HVC_ASSIGN_OR_RETURN(coordinates,
                             table_column(dir / manifest.coordinate_table(),
                                          manifest.coordinate_column(), frames.size()));
        break;
      }
      default:
        break;  // the frame order, already set
    }
    for (std::size_t i = 0; i < coordinates.size(); ++i) {
      frames[i].reaction_coordinate = coordinates[i];
    }
  }
  SeriesManifestContents out;
  out.options.notes = std::move(notes);
  HVC_RETURN_IF_ERROR(check_world_points(manifest, path, out.options));
  out.frames = std::move(frames);
  return out;
}

}  // namespace hvc
