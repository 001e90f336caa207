// One tile of pixels through the packet renderer, for any packet type F (simd_lanes.h,
// simd_lanes_avx2.h): each lane's ray set up by the scalar code, the march on all lanes at once
// (kernels/render/ray_march.h for F), each lane finished by the scalar code. Included by the
// one file built for each instruction set, inside its flattened entry point's reach.
#pragma once

#include <cstdint>

#include "kernels/render/ray_march.h"

namespace hvc::simd {

template <int kLanes>
struct TileRays {
  Ray ray[kLanes];
  RaySetup setup[kLanes];
  bool in_image[kLanes];
};

// The lanes' rays as packets: positions and directions in world and index space, the march's
// stretch (empty for lanes outside the image or missing the grid) and the samples so far.
template <typename F>
struct PacketRays {
  Vec3<F> origin, direction, u_origin, u_direction;
  F t, t_end, jitter;
  lane_int_t<F> samples;
};

template <typename F, int kLanes>
inline PacketRays<F> pack(const TileRays<kLanes>& tile) {
  alignas(64) float f[15][kLanes];  // four vectors, then t, t_end and the jitter
  alignas(64) int samples[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    const Ray& r = tile.ray[l];
    const RaySetup& s = tile.setup[l];
    const bool march = tile.in_image[l] && s.hit;
    const Vec3f v[4] = {r.origin, r.direction, s.u_origin, s.u_direction};
    for (int k = 0; k < 4; ++k) {
      f[3 * k + 0][l] = v[k].x;
      f[3 * k + 1][l] = v[k].y;
      f[3 * k + 2][l] = v[k].z;
    }
    f[12][l] = march ? s.t : 0.0f;  // an empty stretch: the lane never marches
    f[13][l] = march ? s.t_end : 0.0f;
    f[14][l] = s.jitter;
    samples[l] = s.samples;
  }
  PacketRays<F> p;
  Vec3<F>* vectors[4] = {&p.origin, &p.direction, &p.u_origin, &p.u_direction};
  for (int k = 0; k < 4; ++k) {
    load_lanes(f[3 * k], vectors[k]->x);
    load_lanes(f[3 * k + 1], vectors[k]->y);
    load_lanes(f[3 * k + 2], vectors[k]->z);
  }
  load_lanes(f[12], p.t);
  load_lanes(f[13], p.t_end);
  load_lanes(f[14], p.jitter);
  load_lanes(samples, p.samples);
  return p;
}

// Marches one tile of kTileWidth x (lanes / kTileWidth) pixels and stores its pixels; returns
// the samples taken.
template <typename F, int kTileWidth>
inline std::uint64_t render_tile(const RenderParams& rp, const RenderVolumes& v, int x0, int y0,
                                 unsigned char* rgb8, float* rgb) {
  constexpr int kLanes = F::kLanes;
  const int w = rp.camera.width, h = rp.camera.height;
  TileRays<kLanes> tile;
  for (int l = 0; l < kLanes; ++l) {
    const int x = x0 + l % kTileWidth, y = y0 + l / kTileWidth;
    tile.in_image[l] = x < w && y < h;
    tile.ray[l] = camera_ray(rp.camera, float(x) + 0.5f, float(y) + 0.5f);
    tile.setup[l] = tile.in_image[l] ? setup_ray(rp, v, tile.ray[l], x, y) : RaySetup{};
  }
  const PacketRays<F> p = pack<F>(tile);
  AccumulatorT<F> acc;
  lane_int_t<F> samples = p.samples;
  march_volume(rp, v, -p.direction, p.origin, p.direction, p.u_origin, p.u_direction, p.t, p.t_end,
               p.jitter, acc, samples);

  alignas(64) double colour[3][kLanes], transmittance[kLanes];
  alignas(64) int counts[kLanes];
  store_lanes(colour[0], acc.colour_sum.x);
  store_lanes(colour[1], acc.colour_sum.y);
  store_lanes(colour[2], acc.colour_sum.z);
  store_lanes(transmittance, acc.transmittance);
  store_lanes(counts, samples);
  std::uint64_t total = 0;
  for (int l = 0; l < kLanes; ++l) {
    if (!tile.in_image[l]) continue;
    const int x = x0 + l % kTileWidth, y = y0 + l / kTileWidth;
    PixelResult r;
    if (tile.setup[l].hit) {
      Accumulator a;
      a.colour_sum = {colour[0][l], colour[1][l], colour[2][l]};
      a.transmittance = transmittance[l];
      r = finish_ray(rp, v, tile.ray[l], tile.setup[l], a, counts[l]);
    } else {
      r.colour = rp.background;
    }
    store_pixel(r, w, x, y, rgb8, rgb);
    total += static_cast<std::uint64_t>(r.samples);
  }
  return total;
}

// Rows of tiles first, first + stride, ...; returns the samples taken.
template <typename F, int kTileWidth>
inline std::uint64_t render_tile_rows_of(const RenderParams& rp, const RenderVolumes& volumes,
                                         int first, int stride, unsigned char* rgb8, float* rgb) {
  constexpr int kTileHeight = F::kLanes / kTileWidth;
  std::uint64_t samples = 0;
  const int w = rp.camera.width, h = rp.camera.height;
  for (int ty = first; ty * kTileHeight < h; ty += stride)
    for (int x0 = 0; x0 < w; x0 += kTileWidth)
      samples += render_tile<F, kTileWidth>(rp, volumes, x0, ty * kTileHeight, rgb8, rgb);
  return samples;
}

}  // namespace hvc::simd
