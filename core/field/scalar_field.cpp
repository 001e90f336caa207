#include "core/field/scalar_field.h"

#include <algorithm>

#include "kernels/field/trilinear.h"

namespace hvc {

double ScalarField::sample_world(Vec3d p) const {
  return sample_trilinear(values.data(), grid.dims, grid.geometry.index_from_world(p));
}

FieldStats ScalarField::stats() const {
  FieldStats s;
  if (values.empty()) return s;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  s.min = *lo;
  s.max = *hi;
  long double sum = 0.0L;  // long double: millions of terms of mixed magnitude
  for (double v : values) sum += v;
  s.mean = static_cast<double>(sum / static_cast<long double>(values.size()));
  return s;
}

}  // namespace hvc
