// hvcast-fields: a field evaluated from a wavefunction file on a grid, written as a cube, to
// compare with other programs' cubes or to make one.
//   hvcast-fields WAVEFUNCTION [--quantity density] (--like CUBE | [--margin BOHR]
//                 [--spacing BOHR]) [--threads N] --out FILE.cube
// WAVEFUNCTION: a Molden file or a Gaussian formatted checkpoint (FCHK), told apart by content.
// Prints the grid, the time it took, points per second and the integrated electron count.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/chem/basis_evaluation.h"
#include "core/chem/fchk_io.h"
#include "core/chem/molden_io.h"
#include "core/field/cube_io.h"
#include "core/util/cli_args.h"
#include "core/util/text_source.h"
#include "core/util/tool_main.h"

namespace {

constexpr const char* kUsage =
    "usage: hvcast-fields WAVEFUNCTION [--quantity density|esp] (--like CUBE | [--margin BOHR]\n"
    "                     [--spacing BOHR]) [--threads N] --out FILE.cube\n"
    "  Evaluates the electron density (or the electrostatic potential) of a Molden or FCHK file\n"
    "  on the grid of CUBE, or on a box\n"
    "  around the atoms (4 bohr beyond them, 0.2 bohr apart by default), on this machine's cores,\n"
    "  and writes it as a cube (.gz compresses). The ESP takes every shell pair's integrals at\n"
    "  every point (no screening yet): use coarse grids.\n";

hvc::StatusOr<hvc::Wavefunction> read_wavefunction(const std::string& path) {
  HVC_ASSIGN_OR_RETURN(auto src, hvc::TextSource::open_file(path));
  std::string_view line;
  for (int i = 0; i < 5 && src->next_line(line); ++i) {
    if (line.find('[') != std::string_view::npos) return hvc::read_molden_file(path);
  }
  auto fchk = hvc::read_fchk_file(path);
  if (fchk.ok()) return fchk;
  return hvc::invalid_argument(path +
                               ": neither a Molden file (no [...] section in its first lines) "
                               "nor a formatted checkpoint: " +
                               fchk.status().message());
}

}  // namespace

int main(int argc, char** argv) {
  std::string input, like, out, quantity = "density";
  double margin = 4.0, spacing = 0.2;
  int threads = 0;
  auto parse = [&]() -> hvc::Status {
    hvc::ArgCursor args(argc, argv);
    while (!args.done()) {
      const std::string flag(args.flag());
      if (flag.rfind("--", 0) != 0) {
        if (!input.empty()) return hvc::invalid_argument("one wavefunction file, not two");
        input = flag;
        args.skip();
        continue;
      }
      HVC_ASSIGN_OR_RETURN(const std::string_view v, args.value());
      if (flag == "--like") {
        like = v;
      } else if (flag == "--out") {
        out = v;
      } else if (flag == "--quantity") {
        quantity = v;
      } else if (flag == "--margin" || flag == "--spacing") {
        HVC_ASSIGN_OR_RETURN(const double x, hvc::parse_number_arg(flag, v));
        if (!(x > 0 && x <= 100)) return hvc::invalid_argument(flag + " must be in (0, 100] bohr");
        (flag == "--margin" ? margin : spacing) = x;
      } else if (flag == "--threads") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 0, 1024));
        threads = static_cast<int>(n);
      } else {
        return hvc::invalid_argument("unknown flag " + flag);
      }
    }
    if (input.empty()) return hvc::invalid_argument("give a Molden or FCHK file");
    if (out.empty()) return hvc::invalid_argument("--out FILE.cube is required");
    if (quantity != "density" && quantity != "esp") {
      return hvc::invalid_argument("--quantity: density or esp, not '" + quantity + "'");
    }
    return hvc::ok_status();
  };
  auto run = [&]() -> int {
    auto w = read_wavefunction(input);
    if (!w.ok()) return hvc::tool_failure("hvcast-fields", w.status());
    for (const auto& note : w->notes) std::printf("%s: %s\n", input.c_str(), note.c_str());
    auto basis = hvc::prepare_evaluation(*w);
    if (!basis.ok()) return hvc::tool_failure("hvcast-fields", basis.status());
    hvc::CubeFile cube;
    const bool esp = quantity == "esp";
    cube.comment1 = std::string("hvcast-fields: ") +
                    (esp ? "electrostatic potential" : "electron density") + " from " + input;
    cube.comment2 = esp ? "Property: ESP [hartree/e]" : "Property: density [e/bohr^3]";
    cube.atoms = w->atoms;
    if (!like.empty()) {
      auto reference = hvc::read_cube_file(like);
      if (!reference.ok()) return hvc::tool_failure("hvcast-fields", reference.status());
      cube.grid = reference->grid;
    } else {
      hvc::Vec3d lo = w->atoms.front().pos_bohr, hi = lo;
      for (const auto& a : w->atoms) {
        lo = {std::min(lo.x, a.pos_bohr.x), std::min(lo.y, a.pos_bohr.y),
              std::min(lo.z, a.pos_bohr.z)};
        hi = {std::max(hi.x, a.pos_bohr.x), std::max(hi.y, a.pos_bohr.y),
              std::max(hi.z, a.pos_bohr.z)};
      }
      lo = lo - hvc::Vec3d{margin, margin, margin};
      hi = hi + hvc::Vec3d{margin, margin, margin};
      auto count = [&](double extent) { return static_cast<int>(std::ceil(extent / spacing)) + 1; };
      auto grid = hvc::Grid::create({count(hi.x - lo.x), count(hi.y - lo.y), count(hi.z - lo.z)},
                                    lo, {spacing, 0, 0}, {0, spacing, 0}, {0, 0, spacing});
      if (!grid.ok()) return hvc::tool_failure("hvcast-fields", grid.status());
      cube.grid = *grid;
    }
    const auto t0 = std::chrono::steady_clock::now();
    cube.fields.push_back(esp ? hvc::esp_on_grid(*basis, cube.grid, threads)
                              : hvc::density_on_grid(*basis, cube.grid, threads));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto d = cube.grid.dims;
    const double points = double(d.count());
    const hvc::Vec3d a0 = cube.grid.axis(0), a1 = cube.grid.axis(1), a2 = cube.grid.axis(2);
    const double voxel = std::abs(hvc::dot(a0, hvc::cross(a1, a2)));
    double electrons = 0;
    for (double v : cube.fields.front().values) electrons += v * voxel;
    std::printf(
        "%s of %s (%d functions, %zu shells) on %dx%dx%d points in %.3f s on the CPU: "
        "%.3g points/s",
        quantity.c_str(), input.c_str(), basis->functions, basis->shells.size(), d.nx, d.ny, d.nz,
        seconds, points / seconds);
    if (esp) {
      std::printf("\n");
    } else {
      std::printf("; %.4f electrons on the grid (%.0f in the orbitals)\n", electrons,
                  w->electron_count());
    }
    if (auto s = hvc::write_cube_file(out, cube, {.significant_digits = 8}); !s.ok()) {
      return hvc::tool_failure("hvcast-fields", s);
    }
    return 0;
  };
  return hvc::tool_main("hvcast-fields", kUsage, argc, argv, parse, run);
}
