#include "core/backend/render_data.h"

namespace hvc {

bool same_layout(const VolumeLayout& a, const VolumeLayout& b) {
  if (!(a.dims == b.dims)) return false;
  for (int r = 0; r < 3; ++r) {
    if (a.geometry.origin[r] != b.geometry.origin[r]) return false;
    for (int c = 0; c < 3; ++c)
      if (a.geometry.axes.m[r][c] != b.geometry.axes.m[r][c]) return false;
  }
  return true;
}

}  // namespace hvc
