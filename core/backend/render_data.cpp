#include "core/backend/render_data.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/log.h"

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

VolumeLayout volume_layout(GridDims dims, const GridGeometry& geometry) {
  VolumeLayout l;
  l.dims = dims;
  l.geometry.origin = vec_cast<float>(geometry.origin);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      l.geometry.axes.m[r][c] = static_cast<float>(geometry.axes.m[r][c]);
      l.geometry.inverse_axes.m[r][c] = static_cast<float>(geometry.inverse_axes.m[r][c]);
    }
  return l;
}

NodeVolume::NodeVolume(VolumeLayout grid, std::vector<float> values)
    : layout(grid), values_(std::move(values)) {}

NodeVolume::NodeVolume(VolumeLayout grid, std::unique_ptr<const VolumeStorage> resident)
    : layout(grid), resident_(std::move(resident)), on_host_(resident_ == nullptr) {}

NodeVolume::NodeVolume(const NodeVolume& other) : layout(other.layout), values_(other.values()) {}

NodeVolume::NodeVolume(NodeVolume&& other) noexcept
    : layout(other.layout),
      resident_(std::move(other.resident_)),
      on_host_(other.on_host_.load()),
      values_(std::move(other.values_)) {}

const std::vector<float>& NodeVolume::values() const {
  if (on_host_.load(std::memory_order_acquire)) return values_;
  std::lock_guard<std::mutex> lock(host_mutex_);
  if (!on_host_.load(std::memory_order_relaxed)) {
    values_.resize(layout.dims.count());
    const Status s = resident_->download(values_.data(), values_.size());
    if (!s.ok()) {
      log::get("backend")->error("a node volume's values could not be brought to the host: {}",
                                 s.to_string());
      std::fill(values_.begin(), values_.end(), std::numeric_limits<float>::quiet_NaN());
    }
    on_host_.store(true, std::memory_order_release);
  }
  return values_;
}

Status NodeVolume::wait_ready() const { return resident_ ? resident_->wait() : ok_status(); }

}  // namespace hvc
