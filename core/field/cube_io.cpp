#include "core/field/cube_io.h"

#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "core/chem/elements.h"
#include "core/util/numbers.h"
#include "core/util/text_source.h"

namespace hvc {

const char* length_unit_name(LengthUnit u) {
  return u == LengthUnit::kAngstrom ? "angstrom" : "bohr";
}

namespace {

constexpr int kMaxHeaderTokens = 8;
constexpr long long kMaxAxisCount = 1 << 20;
constexpr long long kMaxAtoms = 1 << 20;

class CubeParser {
 public:
  CubeParser(TextSource& src, const CubeReadOptions& options) : src_(src), options_(options) {}

  StatusOr<CubeFile> parse() {
    CubeFile cube;
    std::string_view line;
    HVC_RETURN_IF_ERROR(read_line(line, "the first title line"));
    cube.comment1 = std::string(line);
    HVC_RETURN_IF_ERROR(read_line(line, "the second title line"));
    cube.comment2 = std::string(line);

    long long natoms = 0;
    int nval = 1;
    bool nval_given = false;
    Vec3d origin;
    HVC_RETURN_IF_ERROR(parse_origin_line(natoms, origin, nval, nval_given));

    GridDims dims;
    Vec3d axes[3];
    int sign = 0;
    const int first_axis_line = src_.line_number() + 1;
    for (int a = 0; a < 3; ++a) {
      long long n = 0;
      HVC_RETURN_IF_ERROR(parse_axis_line(a, n, axes[a]));
      const int s = n < 0 ? -1 : 1;
      if (sign != 0 && s != sign) {
        return error(src_.line_number(),
                     "voxel counts disagree in sign (negative means angstrom for all axes)");
      }
      sign = s;
      (a == 0 ? dims.nx : (a == 1 ? dims.ny : dims.nz)) = static_cast<int>(n < 0 ? -n : n);
    }
    cube.file_unit = sign < 0 ? LengthUnit::kAngstrom : LengthUnit::kBohr;
    const double to_bohr = sign < 0 ? kBohrPerAngstrom : 1.0;

    for (long long n = 0; n < (natoms < 0 ? -natoms : natoms); ++n) {
      Atom atom;
      HVC_RETURN_IF_ERROR(parse_atom_line(atom));
      atom.pos_bohr = atom.pos_bohr * to_bohr;
      cube.atoms.push_back(atom);
    }
    if (natoms < 0) {
      HVC_RETURN_IF_ERROR(parse_dataset_ids(cube.dataset_ids));
      const int m = static_cast<int>(cube.dataset_ids.size());
      if (nval_given && nval != m) {
        return error(src_.line_number(), "the origin line says " + std::to_string(nval) +
                                             " values per voxel but the id line lists " +
                                             std::to_string(m));
      }
      nval = m;
    }

    // Refuse before allocating: the counts come from the file and may be absurd.
    const long double bytes = static_cast<long double>(dims.nx) * dims.ny * dims.nz * nval *
                              static_cast<long double>(sizeof(double));
    if (bytes > static_cast<long double>(options_.max_bytes)) {
      return Status(StatusCode::kResourceExhausted,
                    src_.name() + ":" + std::to_string(first_axis_line) + ": a " +
                        std::to_string(dims.nx) + "x" + std::to_string(dims.ny) + "x" +
                        std::to_string(dims.nz) + " grid with " + std::to_string(nval) +
                        " value(s) per voxel needs " +
                        std::to_string(static_cast<unsigned long long>(bytes)) +
                        " bytes, over the limit of " + std::to_string(options_.max_bytes));
    }

    auto grid = Grid::create(dims, origin * to_bohr, axes[0] * to_bohr, axes[1] * to_bohr,
                             axes[2] * to_bohr);
    if (!grid.ok()) return error(first_axis_line, grid.status().message());
    cube.grid = *grid;

    cube.fields.resize(static_cast<std::size_t>(nval));
    for (int v = 0; v < nval; ++v) {
      ScalarField& f = cube.fields[static_cast<std::size_t>(v)];
      f.grid = cube.grid;
      f.values.assign(dims.count(), 0.0);
      if (!cube.dataset_ids.empty()) {
        f.name = "dataset " + std::to_string(cube.dataset_ids[static_cast<std::size_t>(v)]);
      } else if (nval > 1) {
        f.name = "value " + std::to_string(v + 1);
      }
    }
    HVC_RETURN_IF_ERROR(parse_data(cube));
    return cube;
  }

 private:
  Status error(int line, const std::string& what) const {
    return invalid_argument(src_.name() + ":" + std::to_string(line) + ": " + what);
  }

  Status read_line(std::string_view& line, const char* expected) {
    if (src_.next_line(line)) return ok_status();
    if (!src_.status().ok()) return src_.status();
    return error(src_.line_number() + 1,
                 std::string("unexpected end of file, expected ") + expected);
  }

  Status real_at(std::string_view tok, const char* what, double& out) {
    auto v = parse_real(tok);
    if (!v)
      return error(src_.line_number(), std::string("expected a number for ") + what + ", found '" +
                                           std::string(tok) + "'");
    if (!std::isfinite(*v)) {
      return error(src_.line_number(),
                   std::string(what) + " is not finite ('" + std::string(tok) + "')");
    }
    out = *v;
    return ok_status();
  }

  Status integer_at(std::string_view tok, const char* what, long long& out) {
    auto v = parse_integer(tok);
    if (!v)
      return error(src_.line_number(), std::string("expected an integer for ") + what +
                                           ", found '" + std::string(tok) + "'");
    out = *v;
    return ok_status();
  }

  Status parse_origin_line(long long& natoms, Vec3d& origin, int& nval, bool& nval_given) {
    std::string_view line;
    HVC_RETURN_IF_ERROR(read_line(line, "the atom count and origin"));
    std::string_view t[kMaxHeaderTokens];
    const int n = split_tokens(line, t, kMaxHeaderTokens);
    if (n < 4 || n > 5) {
      return error(src_.line_number(), "expected 'atoms x0 y0 z0 [values per voxel]', found " +
                                           std::to_string(n) + " fields");
    }
    HVC_RETURN_IF_ERROR(integer_at(t[0], "the atom count", natoms));
    if (natoms > kMaxAtoms || natoms < -kMaxAtoms) {
      return error(src_.line_number(), "absurd atom count " + std::to_string(natoms));
    }
    for (int c = 0; c < 3; ++c) HVC_RETURN_IF_ERROR(real_at(t[1 + c], "the origin", origin[c]));
    if (n == 5) {
      long long v = 0;
      HVC_RETURN_IF_ERROR(integer_at(t[4], "the values per voxel", v));
      if (v < 1 || v > 4096) {
        return error(src_.line_number(),
                     "values per voxel must be 1..4096, found " + std::to_string(v));
      }
      nval = static_cast<int>(v);
      nval_given = true;
    }
    return ok_status();
  }

  Status parse_axis_line(int axis, long long& count, Vec3d& step) {
    static const char* kNames[3] = {"the first axis line", "the second axis line",
                                    "the third axis line"};
    std::string_view line;
    HVC_RETURN_IF_ERROR(read_line(line, kNames[axis]));
    std::string_view t[kMaxHeaderTokens];
    const int n = split_tokens(line, t, kMaxHeaderTokens);
    if (n != 4) {
      return error(src_.line_number(), std::string("expected 'count dx dy dz' on ") + kNames[axis] +
                                           ", found " + std::to_string(n) + " fields");
    }
    HVC_RETURN_IF_ERROR(integer_at(t[0], "the voxel count", count));
    if (count == 0)
      return error(src_.line_number(), "voxel count is zero on axis " + std::to_string(axis + 1));
    if (count > kMaxAxisCount || count < -kMaxAxisCount) {
      return error(src_.line_number(), "absurd voxel count " + std::to_string(count) + " on axis " +
                                           std::to_string(axis + 1));
    }
    for (int c = 0; c < 3; ++c) HVC_RETURN_IF_ERROR(real_at(t[1 + c], "the axis vector", step[c]));
    return ok_status();
  }

  Status parse_atom_line(Atom& atom) {
    std::string_view line;
    HVC_RETURN_IF_ERROR(read_line(line, "an atom line"));
    std::string_view t[kMaxHeaderTokens];
    const int n = split_tokens(line, t, kMaxHeaderTokens);
    if (n != 5) {
      return error(src_.line_number(), "expected an atom line 'Z charge x y z', found " +
                                           std::to_string(n) + " fields");
    }
    long long z = 0;
    HVC_RETURN_IF_ERROR(integer_at(t[0], "the atomic number", z));
    if (z < 0 || z > kMaxAtomicNumber) {
      return error(src_.line_number(), "atomic number " + std::to_string(z) + " is outside 0..118");
    }
    atom.z = static_cast<int>(z);
    HVC_RETURN_IF_ERROR(real_at(t[1], "the atom charge", atom.charge));
    for (int c = 0; c < 3; ++c)
      HVC_RETURN_IF_ERROR(real_at(t[2 + c], "the atom position", atom.pos_bohr[c]));
    return ok_status();
  }

  // "m id1 id2 ... idm", wrapped over as many lines as the writer liked.
  Status parse_dataset_ids(std::vector<int>& ids) {
    long long m = -1;
    std::string_view line;
    while (m < 0 || static_cast<long long>(ids.size()) < m) {
      HVC_RETURN_IF_ERROR(read_line(line, "the data-set id line (negative atom count)"));
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        if (i >= line.size()) break;
        const std::size_t s = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        long long v = 0;
        HVC_RETURN_IF_ERROR(integer_at(line.substr(s, i - s), "a data-set id", v));
        if (m < 0) {
          if (v < 1 || v > 4096) return error(src_.line_number(), "data-set count must be 1..4096");
          m = v;
        } else if (static_cast<long long>(ids.size()) < m) {
          ids.push_back(static_cast<int>(v));
        } else {
          return error(src_.line_number(), "more data-set ids than the count " + std::to_string(m));
        }
      }
    }
    return ok_status();
  }

  Status parse_data(CubeFile& cube) {
    const GridDims d = cube.grid.dims;
    const int nval = cube.values_per_voxel();
    const std::size_t expected = d.count() * static_cast<std::size_t>(nval);
    std::size_t seen = 0;
    int i = 0, j = 0, k = 0, v = 0;  // file order: i slowest, k fastest, then the value index
    std::size_t dst = 0;
    std::string_view line;
    while (src_.next_line(line)) {
      std::size_t p = 0;
      while (p < line.size()) {
        while (p < line.size() && (line[p] == ' ' || line[p] == '\t')) ++p;
        if (p >= line.size()) break;
        const std::size_t s = p;
        while (p < line.size() && line[p] != ' ' && line[p] != '\t') ++p;
        const std::string_view tok = line.substr(s, p - s);
        if (seen == expected) {
          return error(src_.line_number(), "more values than the header's " + std::to_string(d.nx) +
                                               "x" + std::to_string(d.ny) + "x" +
                                               std::to_string(d.nz) + "x" + std::to_string(nval) +
                                               " = " + std::to_string(expected));
        }
        const auto value = parse_real(tok);
        if (!value) {
          return error(src_.line_number(),
                       "expected a number for value " + std::to_string(seen + 1) + " of " +
                           std::to_string(expected) + ", found '" + std::string(tok) + "'");
        }
        if (!std::isfinite(*value)) {
          return error(src_.line_number(), "value " + std::to_string(seen + 1) +
                                               " is not finite ('" + std::string(tok) + "')");
        }
        if (v == 0) dst = voxel_index(d, i, j, k);
        cube.fields[static_cast<std::size_t>(v)].values[dst] = *value;
        ++seen;
        if (++v == nval) {
          v = 0;
          if (++k == d.nz) {
            k = 0;
            if (++j == d.ny) {
              j = 0;
              ++i;
            }
          }
        }
      }
    }
    if (!src_.status().ok()) return src_.status();
    if (seen < expected) {
      return error(src_.line_number(), "data truncated: expected " + std::to_string(expected) +
                                           " values, found " + std::to_string(seen));
    }
    return ok_status();
  }

  TextSource& src_;
  const CubeReadOptions& options_;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

StatusOr<CubeFile> read_cube_file(const std::string& path, const CubeReadOptions& options) {
  HVC_ASSIGN_OR_RETURN(auto src, TextSource::open_file(path));
  return CubeParser(*src, options).parse();
}

StatusOr<CubeFile> read_cube_text(std::string text, const std::string& name,
                                  const CubeReadOptions& options) {
  auto src = TextSource::from_string(std::move(text), name);
  return CubeParser(*src, options).parse();
}

std::string write_cube_text(const CubeFile& cube, const CubeWriteOptions& options) {
  const int digits = options.significant_digits < 1
                         ? 1
                         : (options.significant_digits > 17 ? 17 : options.significant_digits);
  const double scale = options.unit == LengthUnit::kAngstrom ? 1.0 / kBohrPerAngstrom : 1.0;
  const int count_sign = options.unit == LengthUnit::kAngstrom ? -1 : 1;
  std::string out;
  char buf[128];
  auto real = [&](double x) {
    std::snprintf(buf, sizeof buf, " %.*E", digits - 1, x);
    out += buf;
  };
  auto integer = [&](long long x, int width) {
    std::snprintf(buf, sizeof buf, "%*lld", width, x);
    out += buf;
  };
  auto first_line = [](const std::string& s) { return s.substr(0, s.find('\n')); };
  out += first_line(cube.comment1) + "\n" + first_line(cube.comment2) + "\n";

  const int nval = cube.values_per_voxel();
  const long long natoms = static_cast<long long>(cube.atoms.size());
  integer(cube.dataset_ids.empty() ? natoms : -natoms, 5);
  for (int c = 0; c < 3; ++c) real(cube.grid.origin()[c] * scale);
  if (cube.dataset_ids.empty() && nval > 1) integer(nval, 5);
  out += "\n";
  for (int a = 0; a < 3; ++a) {
    integer(static_cast<long long>(count_sign) * cube.grid.dims[a], 5);
    for (int c = 0; c < 3; ++c) real(cube.grid.axis(a)[c] * scale);
    out += "\n";
  }
  for (const Atom& atom : cube.atoms) {
    integer(atom.z, 5);
    real(atom.charge);
    for (int c = 0; c < 3; ++c) real(atom.pos_bohr[c] * scale);
    out += "\n";
  }
  if (!cube.dataset_ids.empty()) {
    integer(static_cast<long long>(cube.dataset_ids.size()), 5);
    for (std::size_t n = 0; n < cube.dataset_ids.size(); ++n) {
      if (n > 0 && n % 10 == 9) out += "\n";
      integer(cube.dataset_ids[n], 5);
    }
    out += "\n";
  }
  // Six numbers a line and a break after each z row, as Gaussian writes.
  const GridDims d = cube.grid.dims;
  for (int i = 0; i < d.nx; ++i) {
    for (int j = 0; j < d.ny; ++j) {
      int on_line = 0;
      for (int k = 0; k < d.nz; ++k) {
        const std::size_t idx = voxel_index(d, i, j, k);
        for (int v = 0; v < nval; ++v) {
          real(cube.fields[static_cast<std::size_t>(v)].values[idx]);
          if (++on_line == 6) {
            out += "\n";
            on_line = 0;
          }
        }
      }
      if (on_line != 0) out += "\n";
    }
  }
  return out;
}

Status write_cube_file(const std::string& path, const CubeFile& cube,
                       const CubeWriteOptions& options) {
  const std::string text = write_cube_text(cube, options);
  if (options.gzip || ends_with(path, ".gz")) {
    gzFile f = gzopen(path.c_str(), "wb6");
    if (f == nullptr) return unavailable(path + ": cannot open for writing");
    const int n = gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    const int rc = gzclose(f);
    if (n != static_cast<int>(text.size()) || rc != Z_OK) return data_loss(path + ": write failed");
    return ok_status();
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) return unavailable(path + ": cannot open for writing");
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!f) return data_loss(path + ": write failed");
  return ok_status();
}

}  // namespace hvc
