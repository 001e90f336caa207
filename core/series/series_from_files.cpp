#include "core/series/series_from_files.h"

#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "core/chem/elements.h"
#include "core/chem/rigid_fit.h"
#include "core/series/manifest_files.h"

namespace hvc {

StatusOr<std::string> inflate_if_gzip(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 2 || static_cast<unsigned char>(bytes[0]) != 0x1f ||
      static_cast<unsigned char>(bytes[1]) != 0x8b) {
    return bytes;
  }
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) return internal_error(name + ": zlib init failed");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  std::string out;
  char buffer[1 << 16];
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(buffer, sizeof buffer - z.avail_out);
    // A concatenated gzip member after the first: go on with it.
    if (rc == Z_STREAM_END && z.avail_in > 0) rc = inflateReset(&z);
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) {
    return invalid_argument(name + ": a gzip file that ends early or is damaged (zlib: " +
                            (z.msg != nullptr ? std::string(z.msg) : std::to_string(rc)) + ")");
  }
  return out;
}

namespace {

enum class Role { kDensity, kEsp };

struct ReadCube {
  const InputFile* file = nullptr;
  CubeFile cube;
  Role role = Role::kDensity;
  std::string why;                   // the rule that decided the role
  std::optional<double> coordinate;  // from the title lines
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has_word(const std::string& text, const std::string& word) {
  const std::regex re("(^|[^a-z])" + word + "([^a-z]|$)");
  return std::regex_search(text, re);
}

double nuclear_charge(const std::vector<Atom>& atoms) {
  double z = 0;
  for (const Atom& a : atoms) z += a.z;
  return z;
}

// The cube's role, by its title lines first and its values second (series_from_files.h).
void classify(ReadCube& c) {
  const std::string title = lower(c.cube.comment1 + " " + c.cube.comment2);
  if (has_word(title, "potential") || has_word(title, "esp") || has_word(title, "mep")) {
    c.role = Role::kEsp;
    c.why = "its title names a potential";
    return;
  }
  if (has_word(title, "density") || has_word(title, "rho")) {
    c.role = Role::kDensity;
    c.why = "its title names a density";
    return;
  }
  const ScalarField& f = c.cube.fields.front();
  const FieldStats s = f.stats();
  const double largest = std::max(std::abs(s.min), std::abs(s.max));
  if (s.min < -1e-3 * largest) {
    c.role = Role::kEsp;
    c.why = "it goes negative, which a density cannot";
    return;
  }
  const double voxel_volume = std::abs(dot(f.grid.axis(0), cross(f.grid.axis(1), f.grid.axis(2))));
  const double electrons = s.mean * double(f.values.size()) * voxel_volume;
  const double charge = nuclear_charge(c.cube.atoms);
  char text[200];
  if (charge > 0 && std::abs(electrons - charge) <= 0.3 * charge) {
    std::snprintf(text, sizeof text,
                  "it integrates to %.2f electrons against a nuclear charge of %.0f", electrons,
                  charge);
    c.role = Role::kDensity;
  } else {
    std::snprintf(text, sizeof text,
                  "it integrates to %.3g, far from the nuclear charge of %.0f, so it is no density",
                  electrons, charge);
    c.role = Role::kEsp;
  }
  c.why = text;
}

std::optional<double> title_coordinate(const CubeFile& cube) {
  static const std::regex re(
      R"((?:reaction[ _]coordinate|coordinate|rc)\s*[=:]\s*([-+]?[0-9]*\.?[0-9]+(?:[eEdD][-+]?[0-9]+)?))",
      std::regex::icase);
  std::smatch m;
  const std::string title = cube.comment1 + "\n" + cube.comment2;
  if (!std::regex_search(title, m, re)) return std::nullopt;
  std::string number = m[1].str();
  std::replace(number.begin(), number.end(), 'd', 'e');
  std::replace(number.begin(), number.end(), 'D', 'e');
  return std::strtod(number.c_str(), nullptr);
}

bool same_geometry(const std::vector<Atom>& a, const std::vector<Atom>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].z != b[i].z || length(a[i].pos_bohr - b[i].pos_bohr) > 1e-3) return false;
  }
  return true;
}

bool inside_box(const Grid& g, Vec3d p) {
  const Vec3d idx = g.geometry.index_from_world(p);
  const GridDims d = g.dims;
  constexpr double slack = 0.5;
  return idx.x >= -slack && idx.y >= -slack && idx.z >= -slack && idx.x <= d.nx - 1 + slack &&
         idx.y <= d.ny - 1 + slack && idx.z <= d.nz - 1 + slack;
}

struct Frame {
  ReadCube* density = nullptr;
  ReadCube* esp = nullptr;
  const std::vector<Atom>& atoms() const { return density->cube.atoms; }
  const std::string& first_name() const { return density->file->name; }
};

// Mass-weighted distance between two geometries after removing their rigid motion.
StatusOr<double> distance(const std::vector<Atom>& a, const std::vector<Atom>& b) {
  HVC_ASSIGN_OR_RETURN(const RigidFit fit, fit_rigid_motion(a, b));
  return fit.rmsd_bohr;
}

// The chain of nearest geometries from one end of the path (series_from_files.h).
StatusOr<std::vector<std::size_t>> chain_order(const std::vector<Frame>& frames, std::string& why) {
  const std::size_t n = frames.size();
  std::vector<std::vector<double>> d(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      HVC_ASSIGN_OR_RETURN(d[i][j], distance(frames[i].atoms(), frames[j].atoms()));
      d[j][i] = d[i][j];
    }
  }
  std::size_t a = 0, b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (d[i][j] > d[a][b]) a = i, b = j;
    }
  }
  const std::size_t start = frames[a].first_name() <= frames[b].first_name() ? a : b;
  std::vector<std::size_t> order = {start};
  std::vector<bool> used(n, false);
  used[start] = true;
  while (order.size() < n) {
    std::size_t best = n;
    for (std::size_t j = 0; j < n; ++j) {
      if (!used[j] && (best == n || d[order.back()][j] < d[order.back()][best])) best = j;
    }
    used[best] = true;
    order.push_back(best);
  }
  why = "the chain of nearest geometries from " + frames[start].first_name() +
        ", one end of the path (the two geometries farthest apart)";
  return order;
}

// Each frame's index in the XYZ trajectory: its nearest geometry there.
StatusOr<std::vector<std::size_t>> xyz_order(const std::vector<Frame>& frames,
                                             const std::vector<std::vector<Atom>>& xyz,
                                             const std::string& xyz_name, std::string& why) {
  std::vector<std::pair<std::size_t, std::size_t>> matched;  // xyz index, frame
  double worst = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::size_t best = 0;
    double best_d = 1e300;
    for (std::size_t g = 0; g < xyz.size(); ++g) {
      auto dist = distance(frames[f].atoms(), xyz[g]);
      if (!dist.ok()) {
        return invalid_argument(xyz_name + ": its geometries are not the cubes' atoms (" +
                                dist.status().message() + ")");
      }
      if (*dist < best_d) best_d = *dist, best = g;
    }
    worst = std::max(worst, best_d);
    matched.emplace_back(best, f);
  }
  std::sort(matched.begin(), matched.end());
  for (std::size_t i = 1; i < matched.size(); ++i) {
    if (matched[i].first == matched[i - 1].first) {
      return invalid_argument(xyz_name + ": " + frames[matched[i].second].first_name() + " and " +
                              frames[matched[i - 1].second].first_name() +
                              " both lie nearest its geometry " +
                              std::to_string(matched[i].first + 1));
    }
  }
  std::vector<std::size_t> order;
  for (const auto& m : matched) order.push_back(m.second);
  char text[160];
  std::snprintf(text, sizeof text,
                " (each frame matched to its nearest geometry there, within %.3f bohr)", worst);
  why = "the order of the geometries in " + xyz_name + text;
  return order;
}

std::string short_name(const std::string& file) {
  const auto slash = file.find_last_of('/');
  std::string base = slash == std::string::npos ? file : file.substr(slash + 1);
  const auto dot = base.find('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

// One file as read: a cube, or else an XYZ trajectory.
struct ParsedFile {
  std::optional<CubeFile> cube;
  std::vector<std::vector<Atom>> trajectory;
};

StatusOr<ParsedFile> parse_file(const InputFile& file, const CubeReadOptions& options) {
  HVC_ASSIGN_OR_RETURN(std::string text, inflate_if_gzip(*file.bytes, file.name));
  auto cube = read_cube_text(text, file.name, options);
  ParsedFile out;
  if (cube.ok()) {
    if (cube->values_per_voxel() != 1) {
      return invalid_argument(file.name + ": a cube of " +
                              std::to_string(cube->values_per_voxel()) +
                              " values per voxel (orbitals?); give one density or ESP per file");
    }
    if (cube->atoms.empty()) {
      return invalid_argument(file.name +
                              ": a cube that states no atoms (frames are made by pairing the "
                              "cubes' atoms; write the cube with its molecule)");
    }
    out.cube = std::move(cube).value();
    return out;
  }
  std::istringstream in(text);
  auto trajectory = read_xyz_trajectory(in, file.name);
  if (!trajectory.ok()) {
    return invalid_argument(file.name + ": neither a cube (" + cube.status().message() +
                            ") nor a multi-frame XYZ (" + trajectory.status().message() + ")");
  }
  out.trajectory = std::move(trajectory).value();
  return out;
}

}  // namespace

StatusOr<MadeSeries> make_series_from_files(const std::vector<InputFile>& files,
                                            const CubeReadOptions& options) {
  if (files.empty()) return invalid_argument("no files: give density (and ESP) cubes");
  MadeSeries out;
  std::vector<ReadCube> cubes;
  cubes.reserve(files.size());
  const InputFile* xyz_file = nullptr;
  std::vector<std::vector<Atom>> xyz;
  // Each file parsed on its own thread (reading the cubes is most of the work), then taken in
  // the files' order, so that the first bad file named is always the same one.
  std::vector<StatusOr<ParsedFile>> parsed(files.size(), internal_error("not parsed"));
  {
    std::atomic<std::size_t> next{0};
    const std::size_t threads =
        std::min<std::size_t>(files.size(), std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) {
      pool.emplace_back([&] {
        for (std::size_t i = next++; i < files.size(); i = next++) {
          parsed[i] = parse_file(files[i], options);
        }
      });
    }
    for (auto& t : pool) t.join();
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    const InputFile& file = files[i];
    if (!parsed[i].ok()) return parsed[i].status();
    ParsedFile& p = *parsed[i];
    if (p.cube) {
      ReadCube c;
      c.file = &file;
      c.cube = std::move(*p.cube);
      classify(c);
      c.coordinate = title_coordinate(c.cube);
      out.guesses.push_back(file.name + ": " + (c.role == Role::kEsp ? "an ESP" : "a density") +
                            ", as " + c.why);
      cubes.push_back(std::move(c));
      continue;
    }
    if (xyz_file != nullptr) {
      return invalid_argument(file.name + ": a second XYZ trajectory (" + xyz_file->name +
                              " is the first); give one");
    }
    xyz_file = &file;
    xyz = std::move(p.trajectory);
    out.guesses.push_back(file.name + ": the path's geometries, " + std::to_string(xyz.size()) +
                          " frames of an XYZ trajectory (angstrom)");
  }
  if (cubes.empty()) return invalid_argument("no cube among the files: give density cubes");

  // Frames: the cubes of one geometry.
  std::vector<Frame> frames;
  std::vector<ReadCube*> esps;
  for (ReadCube& c : cubes) {
    if (c.role == Role::kEsp) {
      esps.push_back(&c);
      continue;
    }
    for (const Frame& f : frames) {
      if (same_geometry(f.atoms(), c.cube.atoms)) {
        return invalid_argument(c.file->name + " and " + f.first_name() +
                                " are both densities of the same geometry; give one per frame");
      }
    }
    frames.push_back({&c, nullptr});
  }
  if (frames.empty()) {
    return invalid_argument("every cube is an ESP (" + cubes.front().file->name +
                            ", ...): the surface needs each frame's density");
  }
  for (ReadCube* e : esps) {
    Frame* home = nullptr;
    for (Frame& f : frames) {
      if (same_geometry(f.atoms(), e->cube.atoms)) home = &f;
    }
    if (home == nullptr) {
      return invalid_argument(e->file->name +
                              ": an ESP whose atoms match no density's (every ESP needs the "
                              "density of its geometry)");
    }
    if (home->esp != nullptr) {
      return invalid_argument(e->file->name + " and " + home->esp->file->name +
                              " are both ESPs of the geometry of " + home->first_name());
    }
    for (const Atom& a : home->atoms()) {
      if (!inside_box(e->cube.grid, a.pos_bohr)) {
        return invalid_argument(e->file->name + ": its box misses atoms of its density " +
                                home->first_name() + ", so the surface would have no colour");
      }
    }
    home->esp = e;
  }
  for (const Frame& f : frames) {
    const auto& ref = frames.front().atoms();
    if (f.atoms().size() != ref.size()) {
      return invalid_argument(f.first_name() + " has " + std::to_string(f.atoms().size()) +
                              " atoms and " + frames.front().first_name() + " " +
                              std::to_string(ref.size()) + ": every frame needs the same atoms");
    }
    for (std::size_t a = 0; a < ref.size(); ++a) {
      if (f.atoms()[a].z != ref[a].z) {
        return invalid_argument(f.first_name() + ": atom " + std::to_string(a) + " is " +
                                std::string(element_symbol(f.atoms()[a].z)) + " where " +
                                frames.front().first_name() + " has " +
                                std::string(element_symbol(ref[a].z)) +
                                ": every frame needs the same elements in the same order");
      }
    }
  }

  const std::size_t with_esp = static_cast<std::size_t>(
      std::count_if(frames.begin(), frames.end(), [](const Frame& f) { return f.esp != nullptr; }));
  if (with_esp != 0 && with_esp != frames.size()) {
    for (const Frame& f : frames) {
      if (f.esp == nullptr) {
        return invalid_argument(f.first_name() +
                                ": a density without an ESP, where other frames "
                                "have one (give an ESP for every frame, or for none)");
      }
    }
  }
  out.has_esp = with_esp != 0;
  out.guesses.push_back(
      std::to_string(frames.size()) + (frames.size() == 1 ? " frame" : " frames") +
      ": the cubes paired by their atoms (the same count, elements and "
      "positions within 0.001 bohr)" +
      (out.has_esp ? "" : "; no ESP, so the surface has no colour field (white)"));
  // The order and the coordinate.
  std::vector<std::size_t> order(frames.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<double> coordinates;
  std::string order_why, coordinate_why;
  const bool titled = std::all_of(frames.begin(), frames.end(),
                                  [](const Frame& f) { return f.density->coordinate.has_value(); });
  if (frames.size() == 1) {
    order_why = "one frame";
    coordinates = {0.0};
  } else if (xyz_file != nullptr) {
    HVC_ASSIGN_OR_RETURN(order, xyz_order(frames, xyz, xyz_file->name, order_why));
  } else if (titled) {
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return *frames[a].density->coordinate < *frames[b].density->coordinate;
    });
    for (std::size_t i : order) coordinates.push_back(*frames[i].density->coordinate);
    order_why = "the reaction coordinate the cubes' titles give";
    coordinate_why = "as the titles give it";
    for (std::size_t i = 1; i < coordinates.size(); ++i) {
      if (!(coordinates[i] > coordinates[i - 1])) {
        return invalid_argument(frames[order[i]].first_name() + " and " +
                                frames[order[i - 1]].first_name() +
                                " give the same reaction coordinate in their titles");
      }
    }
  } else {
    HVC_ASSIGN_OR_RETURN(order, chain_order(frames, order_why));
  }
  if (coordinates.empty()) {
    std::vector<std::vector<Atom>> geometries;
    for (std::size_t i : order) geometries.push_back(frames[i].atoms());
    HVC_ASSIGN_OR_RETURN(coordinates, path_length_coordinates(geometries));
    coordinate_why = "the mass-weighted path length (amu^1/2 bohr) along the aligned geometries";
    for (std::size_t i = 1; i < coordinates.size(); ++i) {
      if (!(coordinates[i] > coordinates[i - 1])) {
        return invalid_argument(frames[order[i]].first_name() + " and " +
                                frames[order[i - 1]].first_name() +
                                " have the same geometry up to a rigid motion: one frame twice?");
      }
    }
  }
  if (frames.size() > 1) {
    out.guesses.push_back("frame order: " + order_why + "; reaction coordinate: " + coordinate_why);
  }

  for (std::size_t k = 0; k < order.size(); ++k) {
    Frame& f = frames[order[k]];
    auto* entry = out.manifest.add_frames();
    char name[32];
    std::snprintf(name, sizeof name, "frame%02zu-", k);
    entry->set_name(name + short_name(f.first_name()));
    entry->set_reaction_coordinate(coordinates[k]);
    entry->set_density(f.density->file->ref);
    if (f.esp != nullptr) entry->set_esp(f.esp->file->ref);
    entry->set_note(f.first_name() + (f.esp != nullptr ? " + " + f.esp->file->name : ""));
    SeriesFrame frame;
    frame.name = entry->name();
    frame.reaction_coordinate = coordinates[k];
    frame.atoms = f.atoms();
    frame.density = std::move(f.density->cube.fields.front());
    frame.density.name = "density";
    if (f.esp != nullptr) {
      frame.esp = std::move(f.esp->cube.fields.front());
    } else {
      frame.esp.grid = frame.density.grid;
      frame.esp.values.assign(frame.density.values.size(), 0.0);
    }
    frame.esp.name = "esp";
    out.frames.push_back(std::move(frame));
  }
  out.manifest.set_reaction_coordinate(coordinate_why);
  return out;
}

}  // namespace hvc
