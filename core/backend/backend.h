// The compute backend: the same per-sample functions (kernels/) run on CPU threads or as CUDA
// kernels, chosen at run time. CPU is the reference and the fallback.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/util/status.h"
#include "kernels/field/grid_index.h"
#include "kernels/math/vec3.h"

namespace hvc {

enum class BackendKind { kCpu, kCuda, kAuto };

const char* backend_kind_name(BackendKind kind);
// "cpu", "cuda", "auto"; anything else is an error naming the value.
StatusOr<BackendKind> parse_backend_kind(std::string_view text);

class Backend {
 public:
  virtual ~Backend() = default;
  virtual BackendKind kind() const = 0;
  // "cpu (2 threads)", "cuda (NVIDIA H100 80GB HBM3, sm_90)".
  virtual std::string describe() const = 0;

  // Trilinear samples of a float volume at index-space points.
  virtual Status sample_points(const std::vector<float>& volume, GridDims dims,
                               const std::vector<Vec3f>& points, std::vector<float>& out) = 0;
};

// Whether this build has the CUDA backend compiled in.
bool cuda_compiled();
// Number of usable CUDA devices (0 when not compiled or none present).
int cuda_device_count();

// kCpu: always. kCuda: an error when CUDA was not built or no device exists (never a silent
// switch). kAuto: CUDA where a device exists, else CPU, said once in the log.
StatusOr<std::unique_ptr<Backend>> make_backend(BackendKind requested);

std::unique_ptr<Backend> make_cpu_backend();
#if HVCAST_HAVE_CUDA
StatusOr<std::unique_ptr<Backend>> make_cuda_backend();
#endif

}  // namespace hvc
