// Samples a float volume at a list of index-space points: the loop body both backends run.
#pragma once

#include "kernels/field/trilinear.h"
#include "kernels/hd.h"

namespace hvc {

HVC_HD inline void sample_point(const float* volume, GridDims dims, const Vec3f* points, float* out,
                                int index) {
  out[index] = sample_trilinear(volume, dims, points[index]);
}

}  // namespace hvc
