// Data derived from a node volume (its stored gradient, its brick value ranges), made once and
// kept while the volume lives: entries hold the volume weakly and go once it is gone.
// Thread-safe; `make` runs under the cache's lock, so each volume's data is made once.
#pragma once

#include <algorithm>
#include <memory>
#include <mutex>
#include <vector>

#include "core/backend/render_data.h"

namespace hvc {

template <typename Derived>
class PerVolumeCache {
 public:
  template <typename Make>
  Derived get(const std::shared_ptr<const NodeVolume>& source, Make&& make) {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [](const Entry& e) { return e.source.expired(); }),
                   entries_.end());
    for (const Entry& e : entries_) {
      if (e.source.lock() == source) return e.value;
    }
    entries_.push_back({source, make(*source)});
    return entries_.back().value;
  }

 private:
  struct Entry {
    std::weak_ptr<const NodeVolume> source;
    Derived value;
  };
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

}  // namespace hvc
