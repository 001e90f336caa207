#include <thread>

#include "core/backend/backend.h"
#include "kernels/field/sample_points.h"

namespace hvc {
namespace {

class CpuBackend final : public Backend {
 public:
  BackendKind kind() const override { return BackendKind::kCpu; }
  std::string describe() const override {
    return "cpu (" + std::to_string(std::thread::hardware_concurrency()) + " hardware threads)";
  }

  Status sample_points(const std::vector<float>& volume, GridDims dims,
                       const std::vector<Vec3f>& points, std::vector<float>& out) override {
    if (volume.size() != dims.count()) return invalid_argument("volume size does not match dims");
    out.resize(points.size());
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      sample_point(volume.data(), dims, points.data(), out.data(), i);
    }
    return ok_status();
  }
};

}  // namespace

std::unique_ptr<Backend> make_cpu_backend() { return std::make_unique<CpuBackend>(); }

#if !HVCAST_HAVE_CUDA
int cuda_device_count() { return 0; }
#endif

}  // namespace hvc
