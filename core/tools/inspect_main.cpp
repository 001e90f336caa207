// hvcast-inspect: prints what a cube file holds (grid, units, atoms, fields).
//   hvcast-inspect [--json] [--max-bytes N] FILE...
// A bad file prints its error on stderr and makes the exit status non-zero; the other files
// are still inspected.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "core/chem/elements.h"
#include "core/field/cube_io.h"
#include "core/util/json_writer.h"
#include "core/util/numbers.h"
#include "core/util/tool_main.h"

namespace {

constexpr const char* kUsage =
    "usage: hvcast-inspect [--json] [--max-bytes N] FILE...\n"
    "  Prints each Gaussian cube file's grid (bohr), the unit the file used, its atoms and\n"
    "  min/max/mean of each field. --json prints one JSON object per file, one per line.\n"
    "  --max-bytes refuses files whose fields need more memory (default 4 GiB).\n";

std::string json_summary(const hvc::CubeFile& cube) {
  hvc::JsonWriter w;
  auto vec = [&](hvc::Vec3d v) { w.begin_array().value(v.x).value(v.y).value(v.z).end_array(); };
  w.begin_object();
  w.key("dims").begin_array();
  for (int a = 0; a < 3; ++a) w.value(cube.grid.dims[a]);
  w.end_array();
  w.key("origin_bohr");
  vec(cube.grid.origin());
  w.key("axes_bohr").begin_array();
  for (int a = 0; a < 3; ++a) vec(cube.grid.axis(a));
  w.end_array();
  w.key("units").value(hvc::length_unit_name(cube.file_unit));
  w.key("values_per_voxel").value(cube.values_per_voxel());
  w.key("atoms").begin_array();
  for (const hvc::Atom& atom : cube.atoms) {
    w.begin_object().key("z").value(atom.z).key("element").value(hvc::element_symbol(atom.z));
    w.key("pos_bohr");
    vec(atom.pos_bohr);
    w.end_object();
  }
  w.end_array();
  w.key("fields").begin_array();
  for (const hvc::ScalarField& f : cube.fields) {
    const hvc::FieldStats s = f.stats();
    w.begin_object().key("min").value(s.min).key("max").value(s.max).key("mean").value(s.mean);
    if (!f.name.empty()) w.key("name").value(f.name);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  return w.str();
}

void print_text(const std::string& path, const hvc::CubeFile& cube) {
  std::printf("%s\n", path.c_str());
  std::printf("  title: %s | %s\n", cube.comment1.c_str(), cube.comment2.c_str());
  std::printf("  units in file: %s (shown below in bohr)\n", hvc::length_unit_name(cube.file_unit));
  const hvc::GridDims d = cube.grid.dims;
  std::printf("  dims: %d x %d x %d (%zu voxels), %d value(s) per voxel\n", d.nx, d.ny, d.nz,
              d.count(), cube.values_per_voxel());
  const hvc::Vec3d o = cube.grid.origin();
  std::printf("  origin: %12.6f %12.6f %12.6f\n", o.x, o.y, o.z);
  for (int a = 0; a < 3; ++a) {
    const hvc::Vec3d v = cube.grid.axis(a);
    std::printf("  axis %d: %12.6f %12.6f %12.6f\n", a + 1, v.x, v.y, v.z);
  }
  std::printf("  atoms: %zu\n", cube.atoms.size());
  for (std::size_t i = 0; i < cube.atoms.size(); ++i) {
    const hvc::Atom& atom = cube.atoms[i];
    std::printf("    %2zu %-2s Z=%-3d %12.6f %12.6f %12.6f\n", i,
                std::string(hvc::element_symbol(atom.z)).c_str(), atom.z, atom.pos_bohr.x,
                atom.pos_bohr.y, atom.pos_bohr.z);
  }
  for (const hvc::Bond& b : hvc::find_bonds(cube.atoms)) {
    std::printf("  bond %d-%d %s %.4f bohr\n", b.a, b.b, hvc::bond_label(cube.atoms, b).c_str(),
                hvc::length(cube.atoms[b.a].pos_bohr - cube.atoms[b.b].pos_bohr));
  }
  for (std::size_t i = 0; i < cube.fields.size(); ++i) {
    const hvc::FieldStats s = cube.fields[i].stats();
    std::printf("  field %zu%s%s: min %.6e  max %.6e  mean %.6e\n", i + 1,
                cube.fields[i].name.empty() ? "" : " ", cube.fields[i].name.c_str(), s.min, s.max,
                s.mean);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  hvc::CubeReadOptions options;
  std::vector<std::string> files;
  auto parse = [&]() -> hvc::Status {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--json") {
        json = true;
      } else if (arg == "--max-bytes") {
        const auto v = i + 1 < argc ? hvc::parse_integer(argv[i + 1]) : std::nullopt;
        if (!v || *v <= 0) return hvc::invalid_argument("--max-bytes needs a positive integer");
        options.max_bytes = static_cast<std::size_t>(*v);
        ++i;
      } else if (!arg.empty() && arg[0] == '-') {
        return hvc::invalid_argument("unknown option '" + arg + "'");
      } else {
        files.push_back(arg);
      }
    }
    if (files.empty()) return hvc::invalid_argument("no cube file given");
    return hvc::ok_status();
  };
  auto run = [&] {
    int failures = 0;
    for (const std::string& path : files) {
      auto cube = hvc::read_cube_file(path, options);
      if (!cube.ok()) {
        std::fprintf(stderr, "hvcast-inspect: %s\n", cube.status().message().c_str());
        ++failures;
        continue;
      }
      if (json) {
        std::cout << json_summary(*cube) << "\n";
      } else {
        print_text(path, *cube);
      }
    }
    std::cout.flush();
    return failures == 0 ? 0 : 1;
  };
  return hvc::tool_main("hvcast-inspect", kUsage, argc, argv, parse, run);
}
