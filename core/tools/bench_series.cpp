// hvcast-bench series: what the series layer costs and how right it is, on the built-in path, in
// one run:
//  - loading: the frames as read (one grid, no alignment) against aligned and resampled onto the
//    world grid;
//  - a time change: the fields at a new t by crossfade against motion-compensated warping;
//  - the nuclei: density maxima along the path for both (ghosts, unresolved hydrogens, distances
//    to the interpolated atoms), and how far C and N jump between frames with and without
//    alignment.
#include <cstdio>

#include "core/data/builtin.h"
#include "core/series/path_maxima.h"
#include "core/tools/bench_util.h"

namespace hvc::bench {
namespace {

double heavy_jump_bohr(const FieldSeries& s) {
  double worst = 0;
  for (int f = 1; f < s.frame_count(); ++f) {
    for (std::size_t a = 0; a < s.frame(f).atoms.size(); ++a) {
      if (s.frame(f).atoms[a].z == 1) continue;
      worst =
          std::max(worst, length(s.frame(f).atoms[a].pos_bohr - s.frame(f - 1).atoms[a].pos_bohr));
    }
  }
  return worst;
}

}  // namespace

int bench_series(int /*argc*/, char** /*argv*/) {
  auto contents = FieldSeries::read_manifest(builtin_reaction_path_manifest());
  exit_on_error(contents.status(), "reading the built-in path");
  std::printf(
      "hvcast-bench series: the built-in HCN -> HNC path, %d frames, CPU (the warp on every "
      "core)\n",
      static_cast<int>(contents->frames.size()));
  SeriesOptions as_read;
  as_read.align_frames = false;
  std::vector<double> raw_ms, aligned_ms;
  StatusOr<FieldSeries> raw = invalid_argument("unset"), aligned = invalid_argument("unset");
  for (int r = 0; r < 3; ++r) {
    double t0 = now_ms();
    raw = FieldSeries::create(contents->frames, as_read);
    raw_ms.push_back(now_ms() - t0);
    t0 = now_ms();
    aligned = FieldSeries::create(contents->frames, contents->options);
    aligned_ms.push_back(now_ms() - t0);
  }
  exit_on_error(raw.status(), "series as read");
  exit_on_error(aligned.status(), "aligned series");
  const GridDims rd = raw->grid().dims, ad = aligned->grid().dims;
  std::printf("\nloading (median of 3)\n");
  std::printf("  as read, one grid %dx%dx%d:            %8.1f ms\n", rd.nx, rd.ny, rd.nz,
              summarise(raw_ms).median);
  std::printf("  aligned + resampled, world %dx%dx%d:   %8.1f ms\n", ad.nx, ad.ny, ad.nz,
              summarise(aligned_ms).median);
  std::printf("  C/N jump between neighbouring frames: %.3f bohr as read, %.3f aligned\n",
              heavy_jump_bohr(*raw), heavy_jump_bohr(*aligned));

  std::printf("\na time change: density and ESP at a new t (median over 20 times)\n");
  for (const auto* series : {&*raw, &*aligned}) {
    for (auto how : {TimeInterpolation::kCrossfade, TimeInterpolation::kMotionCompensatedLinear,
                     TimeInterpolation::kMotionCompensated}) {
      std::vector<double> ms;
      for (int i = 0; i < 20; ++i) {
        const double t = 0.013 + 0.049 * i;
        const double t0 = now_ms();
        auto d = series->density_at(t, how);
        auto e = series->esp_at(t, how);
        exit_on_error(d.status(), "density");
        exit_on_error(e.status(), "esp");
        ms.push_back(now_ms() - t0);
      }
      std::printf("  %-8s %-19s %8.2f ms\n", series == &*raw ? "as read" : "aligned",
                  time_interpolation_name(how), summarise(ms).median);
    }
  }

  std::printf("\nnuclei along the path (101 t, a maximum within 0.4 bohr belongs to the atom)\n");
  std::printf("  series   interpolation       ghosts  H missing  C/N wrong  worst C/N  worst H\n");
  for (const auto* series : {&*raw, &*aligned}) {
    for (auto how : {TimeInterpolation::kCrossfade, TimeInterpolation::kMotionCompensatedLinear,
                     TimeInterpolation::kMotionCompensated}) {
      auto m = maxima_along_path(*series, how);
      exit_on_error(m.status(), "maxima");
      std::printf("  %-8s %-19s %6d  %9d  %9d  %9.3f  %7.3f\n",
                  series == &*raw ? "as read" : "aligned", time_interpolation_name(how), m->ghosts,
                  m->hydrogen_missing, m->heavy_wrong, m->worst_heavy_bohr, m->worst_hydrogen_bohr);
    }
  }
  return 0;
}

}  // namespace hvc::bench
