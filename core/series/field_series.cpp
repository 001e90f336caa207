#include "core/series/field_series.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/util/json_message.h"
#include "hvcast/v1/series.pb.h"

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

}  // namespace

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

StatusOr<FieldSeries> FieldSeries::create(std::vector<SeriesFrame> frames) {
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
      if (!field->grid.same_as(first.density.grid)) {
        return invalid_argument(tag + ": the " + std::string(kind) + " grid (" +
                                field->grid.describe() + ") differs from frame 0's density grid (" +
                                first.density.grid.describe() + ")");
      }
    }
    HVC_RETURN_IF_ERROR(check_atoms_match(first.atoms, f.atoms, tag));
  }
  FieldSeries s;
  s.frames_ = std::move(frames);
  return s;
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

StatusOr<ScalarField> FieldSeries::density_at(double t) const {
  HVC_ASSIGN_OR_RETURN(const FrameBracket b, bracket(t));
  return blend_fields(frame(b.lo).density, frame(b.hi).density, b.weight);
}

StatusOr<ScalarField> FieldSeries::esp_at(double t) const {
  HVC_ASSIGN_OR_RETURN(const FrameBracket b, bracket(t));
  return blend_fields(frame(b.lo).esp, frame(b.hi).esp, b.weight);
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
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open the series manifest");
  std::stringstream text;
  text << in.rdbuf();
  hvcast::v1::SeriesManifest manifest;
  HVC_RETURN_IF_ERROR(
      parse_json_message(text.str(), manifest, path + ": not a valid series manifest"));
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  std::vector<SeriesFrame> frames;
  for (int i = 0; i < manifest.frames_size(); ++i) {
    const auto& entry = manifest.frames(i);
    const std::string where = path + ": frames[" + std::to_string(i) + "]";
    if (entry.density().empty() || entry.esp().empty()) {
      return invalid_argument(where + ": both 'density' and 'esp' file names are required");
    }
    SeriesFrame frame;
    frame.name = entry.name();
    frame.label = entry.label();
    frame.reaction_coordinate = entry.reaction_coordinate();
    frame.energy_hartree = entry.energy_hartree();
    HVC_ASSIGN_OR_RETURN(CubeFile density,
                         read_cube_file((dir / entry.density()).string(), options));
    HVC_ASSIGN_OR_RETURN(CubeFile esp, read_cube_file((dir / entry.esp()).string(), options));
    if (density.values_per_voxel() != 1 || esp.values_per_voxel() != 1) {
      return invalid_argument(where + ": density and esp cubes must hold one value per voxel");
    }
    HVC_RETURN_IF_ERROR(check_atoms_match(density.atoms, esp.atoms, where + " esp"));
    frame.atoms = density.atoms;
    frame.density = std::move(density.fields.front());
    frame.density.name = "density";
    frame.esp = std::move(esp.fields.front());
    frame.esp.name = "esp";
    frames.push_back(std::move(frame));
  }
  auto series = create(std::move(frames));
  if (!series.ok()) return series.status().with_context(path);
  return series;
}

}  // namespace hvc
