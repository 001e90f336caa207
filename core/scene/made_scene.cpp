#include "core/scene/made_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/chem/elements.h"
#include "core/chem/molecule.h"

namespace hvc {

namespace {

constexpr double kIsovalue = 0.001;  // e/bohr^3

std::string format(const char* fmt, double a, double b = 0) {
  char text[256];
  std::snprintf(text, sizeof text, fmt, a, b);
  return text;
}

// Rounded up to two significant digits (0.04231 -> 0.043).
double round_up_2(double x) {
  if (!(x > 0)) return x;
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - 1);
  return std::ceil(x / scale - 1e-9) * scale;
}

double isovalue_for(const FieldSeries& series, std::vector<std::string>& guesses) {
  double lowest_max = 1e300, highest_min = -1e300;
  for (int f = 0; f < series.frame_count(); ++f) {
    const FieldStats s = series.frame(f).density.stats();
    lowest_max = std::min(lowest_max, s.max);
    highest_min = std::max(highest_min, s.min);
  }
  if (highest_min < kIsovalue && lowest_max > kIsovalue) {
    guesses.push_back("isovalue 0.001 e/bohr^3, the molecular surface chemists draw");
    return kIsovalue;
  }
  const double iso = lowest_max / 10;
  guesses.push_back(
      format("isovalue %.3g e/bohr^3: 0.001 is not crossed by every frame's density "
             "(largest values down to %.3g), so a tenth of the smallest maximum",
             iso, lowest_max));
  return iso;
}

double colour_range_for(const FieldSeries& series, bool has_esp, double isovalue,
                        std::vector<std::string>& guesses) {
  if (!has_esp) {
    guesses.push_back("colour range [-1, 1]: there is no ESP, so the colour field is zero (white)");
    return 1.0;
  }
  std::vector<double> near_surface;
  for (int f = 0; f < series.frame_count(); ++f) {
    const SeriesFrame& frame = series.frame(f);
    const auto& rho = frame.density.values;
    const auto& esp = frame.esp.values;
    for (std::size_t i = 0; i < rho.size() && i < esp.size(); ++i) {
      if (rho[i] > 0.5 * isovalue && rho[i] < 2 * isovalue)
        near_surface.push_back(std::abs(esp[i]));
    }
  }
  if (near_surface.empty()) {
    guesses.push_back("colour range [-0.05, 0.05] hartree/e: no voxel lies near the surface");
    return 0.05;
  }
  const std::size_t k = std::min(near_surface.size() - 1,
                                 static_cast<std::size_t>(0.95 * double(near_surface.size())));
  std::nth_element(near_surface.begin(), near_surface.begin() + k, near_surface.end());
  double range = round_up_2(near_surface[k]);
  if (!(range > 0)) range = 0.05;
  guesses.push_back(
      format("colour range [-%.2g, %.2g] hartree/e: the 95th percentile of |ESP| "
             "near the surface (density within a factor of 2 of the isovalue), "
             "symmetric about zero",
             range, range));
  return range;
}

struct ChosenProbe {
  std::string id, bond;  // "" when no atoms bond
  double mean_length = 0;
  double sensitivity = 0;  // 0: the default (one frame: nothing to span)
};

ChosenProbe probe_for(const FieldSeries& series, std::vector<std::string>& guesses) {
  std::map<std::pair<int, int>, std::vector<double>> lengths;
  for (int f = 0; f < series.frame_count(); ++f) {
    const auto& atoms = series.frame(f).atoms;
    for (const Bond& b : find_bonds(atoms)) {
      lengths[{b.a, b.b}].push_back(length(atoms[b.a].pos_bohr - atoms[b.b].pos_bohr));
    }
  }
  ChosenProbe out;
  if (lengths.empty()) {
    guesses.push_back("no probe: no two atoms bond (covalent radii), so the scene is silent");
    return out;
  }
  const auto& atoms = series.frame(0).atoms;
  std::pair<int, int> best{};
  double best_change = -1, best_length = -1;
  for (const auto& [bond, ls] : lengths) {
    const auto [lo, hi] = std::minmax_element(ls.begin(), ls.end());
    const double change = *hi - *lo;
    if (change > best_change + 1e-9 ||
        (std::abs(change - best_change) <= 1e-9 && *hi > best_length)) {
      best = bond;
      best_change = change;
      best_length = *hi;
    }
  }
  const auto& ls = lengths[best];
  double sum = 0;
  for (double l : ls) sum += l;
  out.mean_length = sum / double(ls.size());
  const auto [shortest, longest] = std::minmax_element(ls.begin(), ls.end());
  if (*longest > *shortest * 1.001) {
    out.sensitivity = std::clamp(std::log(2.0) / std::log(*longest / *shortest), 0.5, 12.0);
  }
  const std::string a = std::string(element_symbol(atoms[best.first].z));
  const std::string b = std::string(element_symbol(atoms[best.second].z));
  // By elements where that pair is unique, else by the atoms' indices.
  int same_pair = 0;
  for (const auto& [bond, _] : lengths) {
    const std::string x(element_symbol(atoms[bond.first].z)),
        y(element_symbol(atoms[bond.second].z));
    same_pair += (x == a && y == b) || (x == b && y == a);
  }
  out.bond =
      same_pair == 1 ? a + "-" + b : std::to_string(best.first) + "-" + std::to_string(best.second);
  std::string id = a + "-" + b + "-bond";
  for (char& c : id) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  out.id = same_pair == 1 ? id : "bond-" + out.bond;
  const std::string which = a + "-" + b + " (atoms " + std::to_string(best.first) + "-" +
                            std::to_string(best.second) + ")";
  if (series.frame_count() > 1) {
    guesses.push_back(
        "probe " + out.id + " on the bond " + which +
        format(", whose length changes most along the path (by %.3f bohr); its "
               "mean, %.3f bohr, sounds at 220 Hz",
               best_change, out.mean_length) +
        format(", and the sensitivity %.2f makes the path span an octave", out.sensitivity));
  } else {
    guesses.push_back("probe " + out.id + " on the bond " + which +
                      format(", the longest (one frame: no bond changes); %.3f bohr is the "
                             "sound's reference length",
                             out.mean_length));
  }
  return out;
}

void framing_for(const FieldSeries& series, hvcast::v1::Framing* out,
                 std::vector<std::string>& guesses) {
  Vec3d centre{};
  int n = 0;
  for (int f = 0; f < series.frame_count(); ++f) {
    for (const Atom& a : series.frame(f).atoms) {
      centre = centre + a.pos_bohr;
      ++n;
    }
  }
  centre = centre * (1.0 / std::max(1, n));
  double radius = 0;
  for (int f = 0; f < series.frame_count(); ++f) {
    for (const Atom& a : series.frame(f).atoms)
      radius = std::max(radius, length(a.pos_bohr - centre));
  }
  radius += 4.0;
  out->add_centre_bohr(centre.x);
  out->add_centre_bohr(centre.y);
  out->add_centre_bohr(centre.z);
  out->set_radius_bohr(radius);
  guesses.push_back(
      format("framing: the atoms' sphere, %.2f bohr about their centre (the "
             "farthest atom of any frame plus 4 bohr for the surface)",
             radius));
}

}  // namespace

MadeSceneSpec make_default_scene(const std::string& name, const MadeSeries& made,
                                 const FieldSeries& series) {
  MadeSceneSpec out;
  auto& spec = out.spec;
  auto& guesses = out.guesses;
  spec.set_name(name);
  *spec.mutable_series_manifest() = made.manifest;
  const double iso = isovalue_for(series, guesses);
  const double range = colour_range_for(series, made.has_esp, iso, guesses);
  const ChosenProbe probe = probe_for(series, guesses);
  framing_for(series, spec.mutable_framing(), guesses);

  auto node = [&](const std::string& id) {
    auto* n = spec.add_nodes();
    n->set_id(id);
    return n;
  };
  node("density")->mutable_field()->set_quantity(hvcast::v1::FieldLeaf::DENSITY);
  node("esp")->mutable_field()->set_quantity(hvcast::v1::FieldLeaf::ESP);
  auto* surface = node("surface")->mutable_distance_transform();
  surface->set_input("density");
  surface->set_isovalue(iso);
  surface->set_seeding(hvcast::v1::DistanceTransform::SUBVOXEL);
  node("balls")->mutable_atom_spheres()->set_radius_scale(0.5);
  node("sticks")->mutable_bond_sticks()->set_radius_bohr(0.2);
  auto* overlay = node("overlay")->mutable_sdf_operation();
  overlay->set_op(hvcast::v1::SdfOperation::UNION);
  overlay->add_inputs("balls");
  overlay->add_inputs("sticks");
  auto* tf = node("tf")->mutable_transfer_function();
  tf->set_shape("surface");
  tf->set_colour("esp");
  tf->set_colour_min(-range);
  tf->set_colour_max(range);
  tf->set_surface_extinction(0.8);
  tf->set_shell_thickness_bohr(1.0);
  tf->set_band_count(4);
  auto* light = node("light")->mutable_lighting_volume();
  light->set_transfer_function("tf");
  light->set_resolution_scale(1.0);
  auto* outputs = spec.mutable_outputs();
  outputs->set_geometry("surface");
  outputs->set_transfer_function("tf");
  outputs->set_overlay("overlay");
  outputs->set_lighting("light");
  auto* effects = spec.mutable_effects();
  effects->set_optical_model(hvcast::v1::Effects::SINGLE_SCATTERING);
  effects->set_shading(true);
  effects->set_balls_and_sticks(true);
  effects->set_audio(!probe.id.empty());
  for (double d : {-0.5, -1.0, -0.7}) spec.mutable_light()->add_direction(d);
  spec.mutable_light()->set_intensity(1.0);
  if (!probe.id.empty()) {
    auto* p = spec.add_probes();
    p->set_id(probe.id);
    p->set_bond(probe.bond);
    auto* sound = spec.mutable_sound();
    sound->set_reference_length_bohr(std::clamp(probe.mean_length, 0.1, 100.0));
    sound->set_reference_pitch_hz(220);
    if (probe.sensitivity > 0) sound->set_sensitivity(probe.sensitivity);
  }
  std::string description = "Made from " + std::to_string(series.frame_count()) +
                            (series.frame_count() == 1 ? " frame" : " frames") +
                            ": the density's isosurface as geometry";
  description += made.has_esp ? ", the ESP as colour" : " (no ESP: uncoloured)";
  description += ", atom spheres and bond sticks";
  if (!probe.id.empty()) description += ", the bond " + probe.bond + " as the audio probe";
  spec.set_description(description + ".");
  return out;
}

}  // namespace hvc
