// Gaussian cube files, read as the quantum chemistry codes write them (Gaussian cubegen,
// GAMESS, psi4, NWChem, ORCA, CP2K, Multiwfn) and written so that fields round-trip exactly.
//
// Conventions handled: Bohr by default, negative voxel counts for Angstrom (one flag for
// origin, axes and atoms); non-orthogonal axes; a negative atom count followed by a
// data-set id line (orbital numbers, possibly wrapped); several values per voxel (the fifth
// number on the origin line, or the id count), stored as separate fields; data z-fastest in any
// line layout (read as a token stream) reordered to x-fastest; Fortran D exponents; .gz.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/chem/molecule.h"
#include "core/field/scalar_field.h"
#include "core/util/status.h"

namespace hvc {

enum class LengthUnit { kBohr, kAngstrom };
const char* length_unit_name(LengthUnit u);  // "bohr" / "angstrom"

struct CubeFile {
  std::string comment1, comment2;  // the two title lines, verbatim
  Grid grid;                       // bohr
  LengthUnit file_unit = LengthUnit::kBohr;
  std::vector<Atom> atoms;          // bohr
  std::vector<int> dataset_ids;     // from the id line of a negative-atom-count file
  std::vector<ScalarField> fields;  // one per value per voxel, x fastest

  int values_per_voxel() const { return static_cast<int>(fields.size()); }
};

struct CubeReadOptions {
  // Refuse files whose fields would need more memory than this (checked before allocating).
  std::size_t max_bytes = std::size_t(4) << 30;
};

StatusOr<CubeFile> read_cube_file(const std::string& path, const CubeReadOptions& options = {});
// The same parser over text in memory; name is used in messages.
StatusOr<CubeFile> read_cube_text(std::string text, const std::string& name,
                                  const CubeReadOptions& options = {});

struct CubeWriteOptions {
  // 17 significant digits round-trip every double exactly; writers commonly use 5 or 6.
  int significant_digits = 17;
  LengthUnit unit = LengthUnit::kBohr;  // Angstrom writes negative voxel counts
  bool gzip = false;                    // also chosen by a ".gz" file name
};

Status write_cube_file(const std::string& path, const CubeFile& cube,
                       const CubeWriteOptions& options = {});
std::string write_cube_text(const CubeFile& cube, const CubeWriteOptions& options = {});

}  // namespace hvc
