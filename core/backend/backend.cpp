#include "core/backend/backend.h"

#include "core/util/log.h"

namespace hvc {

const char* backend_kind_name(BackendKind kind) {
  switch (kind) {
    case BackendKind::kCpu:
      return "cpu";
    case BackendKind::kCuda:
      return "cuda";
    case BackendKind::kAuto:
      return "auto";
  }
  return "?";
}

StatusOr<BackendKind> parse_backend_kind(std::string_view text) {
  if (text == "cpu") return BackendKind::kCpu;
  if (text == "cuda") return BackendKind::kCuda;
  if (text == "auto") return BackendKind::kAuto;
  return invalid_argument("backend must be cpu, cuda or auto, not '" + std::string(text) + "'");
}

bool cuda_compiled() { return HVCAST_HAVE_CUDA != 0; }

StatusOr<std::unique_ptr<Backend>> make_backend(BackendKind requested) {
  if (requested == BackendKind::kCpu) return make_cpu_backend();
#if HVCAST_HAVE_CUDA
  if (requested == BackendKind::kCuda) return make_cuda_backend();
  if (cuda_device_count() > 0) {
    auto cuda = make_cuda_backend();
    if (cuda.ok()) return cuda;
    log::get("backend")->warn("CUDA device present but unusable ({}); using the CPU backend",
                              cuda.status().message());
  } else {
    log::get("backend")->info("no CUDA device found; using the CPU backend");
  }
#else
  if (requested == BackendKind::kCuda) {
    return failed_precondition("the CUDA backend was asked for, but this build has no CUDA");
  }
  log::get("backend")->info("built without CUDA; using the CPU backend");
#endif
  return make_cpu_backend();
}

}  // namespace hvc
