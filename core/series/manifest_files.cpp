#include "core/series/manifest_files.h"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/chem/elements.h"
#include "core/chem/rigid_fit.h"
#include "core/util/numbers.h"

namespace hvc {

StatusOr<std::vector<std::filesystem::path>> match_files(const std::filesystem::path& dir,
                                                         const std::string& pattern) {
  namespace fs = std::filesystem;
  const fs::path relative(pattern);
  const std::string name = relative.filename().string();
  if (name.empty()) return invalid_argument("'" + pattern + "': the pattern names no file");
  const fs::path folder = dir / relative.parent_path();
  std::error_code ec;
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    if (fnmatch(name.c_str(), entry.path().filename().c_str(), FNM_PERIOD) == 0) {
      out.push_back(entry.path());
    }
  }
  if (ec)
    return not_found("'" + pattern + "': cannot list " + folder.string() + ": " + ec.message());
  if (out.empty()) return not_found("'" + pattern + "' matches no file in " + folder.string());
  std::sort(out.begin(), out.end());
  return out;
}

StatusOr<std::vector<double>> table_column(const std::filesystem::path& file, int column,
                                           std::size_t rows) {
  std::ifstream in(file);
  if (!in) return not_found(file.string() + ": cannot open the coordinate table");
  if (column < 0) return invalid_argument("coordinate_column must be 0 or more");
  std::vector<double> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::vector<std::string> fields;
    for (std::string w; words >> w;) fields.push_back(w);
    if (fields.empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(number);
    if (static_cast<int>(fields.size()) <= column) {
      return invalid_argument(where + ": no column " + std::to_string(column) + " (the row has " +
                              std::to_string(fields.size()) + ")");
    }
    const auto v = parse_real(fields[static_cast<std::size_t>(column)]);
    if (!v || !std::isfinite(*v)) {
      return invalid_argument(where + ": '" + fields[static_cast<std::size_t>(column)] +
                              "' is not a number");
    }
    out.push_back(*v);
  }
  if (out.size() != rows) {
    return invalid_argument(file.string() + ": " + std::to_string(out.size()) + " rows for " +
                            std::to_string(rows) + " frames");
  }
  return out;
}

StatusOr<std::vector<std::vector<Atom>>> read_xyz_trajectory(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return not_found(file.string() + ": cannot open the XYZ trajectory");
  return read_xyz_trajectory(in, file.string());
}

StatusOr<std::vector<std::vector<Atom>>> read_xyz_trajectory(std::istream& in,
                                                             const std::string& name) {
  std::vector<std::vector<Atom>> frames;
  std::string line;
  int number = 0;
  auto where = [&] { return name + ":" + std::to_string(number); };
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto count = parse_integer(line.substr(0, line.find_last_not_of(" \t\r") + 1));
    if (!count || *count < 1) return invalid_argument(where() + ": expected an atom count");
    if (!std::getline(in, line)) return invalid_argument(where() + ": the comment line is missing");
    ++number;
    std::vector<Atom> atoms;
    for (long long a = 0; a < *count; ++a) {
      if (!std::getline(in, line)) {
        return invalid_argument(where() + ": the frame ends after " + std::to_string(a) + " of " +
                                std::to_string(*count) + " atoms");
      }
      ++number;
      std::istringstream words(line);
      std::string symbol, x, y, z;
      words >> symbol >> x >> y >> z;
      const auto element = atomic_number(symbol);
      const auto px = parse_real(x), py = parse_real(y), pz = parse_real(z);
      if (!element) return invalid_argument(where() + ": '" + symbol + "' is not an element");
      if (!px || !py || !pz) return invalid_argument(where() + ": expected 'El x y z'");
      atoms.push_back({*element, double(*element), Vec3d{*px, *py, *pz} * kBohrPerAngstrom});
    }
    frames.push_back(std::move(atoms));
  }
  if (frames.empty()) return invalid_argument(name + ": no frame");
  return frames;
}

StatusOr<std::vector<double>> path_length_coordinates(
    const std::vector<std::vector<Atom>>& geometries) {
  std::vector<double> out;
  if (geometries.empty()) return out;
  double mass = 0;
  for (const Atom& a : geometries.front()) mass += atomic_mass_dalton(a.z);
  if (mass == 0) mass = double(geometries.front().size());  // elements unknown: unit weights
  out.push_back(0.0);
  for (std::size_t f = 1; f < geometries.size(); ++f) {
    HVC_ASSIGN_OR_RETURN(const RigidFit fit, fit_rigid_motion(geometries[f], geometries[f - 1]));
    out.push_back(out.back() + fit.rmsd_bohr * std::sqrt(mass));
  }
  return out;
}

}  // namespace hvc
