// The frames of a series named by patterns instead of one by one (SeriesManifest.density_files),
// and their reaction coordinate from the frame order, the path length or a table's column.
#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "core/chem/molecule.h"
#include "core/util/status.h"

namespace hvc {

// Files in `dir` / pattern's folder whose names match the pattern's last component (fnmatch: *
// and ? within a name), sorted by name. No match is an error naming the pattern.
StatusOr<std::vector<std::filesystem::path>> match_files(const std::filesystem::path& dir,
                                                         const std::string& pattern);

// Column `column` (0-based) of a whitespace table with `rows` data rows ('#' comments, blank
// lines skipped); errors name the file and line.
StatusOr<std::vector<double>> table_column(const std::filesystem::path& file, int column,
                                           std::size_t rows);

// The frames of an XYZ trajectory (atom count line, comment line, "El x y z" lines in angstrom,
// repeated), in bohr; errors name the file and line.
StatusOr<std::vector<std::vector<Atom>>> read_xyz_trajectory(const std::filesystem::path& file);
// The same from a stream; `name` begins messages.
StatusOr<std::vector<std::vector<Atom>>> read_xyz_trajectory(std::istream& in,
                                                             const std::string& name);

// Cumulative mass-weighted distance between consecutive geometries after removing their rigid
// motion: sqrt(sum m_i |dx_i|^2), amu^1/2 bohr, from 0.
StatusOr<std::vector<double>> path_length_coordinates(
    const std::vector<std::vector<Atom>>& geometries);

}  // namespace hvc
