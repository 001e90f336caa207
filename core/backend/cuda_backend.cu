#include <memory>

#include "core/backend/backend.h"
#include "core/backend/cuda_check.h"
#include "kernels/cuda/sample_points.cuh"

namespace hvc {
namespace {

// Device memory owned for the duration of one call.
template <typename T>
struct DeviceBuffer {
  T* ptr = nullptr;
  ~DeviceBuffer() {
    if (ptr != nullptr) cudaFree(ptr);
  }
  Status allocate(std::size_t count) {
    HVC_CUDA_RETURN_IF_ERROR(cudaMalloc(&ptr, count * sizeof(T)));
    return ok_status();
  }
};

class CudaBackend final : public Backend {
 public:
  explicit CudaBackend(cudaDeviceProp prop) : prop_(prop) {}
  BackendKind kind() const override { return BackendKind::kCuda; }
  std::string describe() const override {
    return std::string("cuda (") + prop_.name + ", sm_" + std::to_string(prop_.major) +
           std::to_string(prop_.minor) + ")";
  }

  Status sample_points(const std::vector<float>& volume, GridDims dims,
                       const std::vector<Vec3f>& points, std::vector<float>& out) override {
    if (volume.size() != dims.count()) return invalid_argument("volume size does not match dims");
    out.resize(points.size());
    if (points.empty()) return ok_status();
    DeviceBuffer<float> d_volume, d_out;
    DeviceBuffer<Vec3f> d_points;
    HVC_RETURN_IF_ERROR(d_volume.allocate(volume.size()));
    HVC_RETURN_IF_ERROR(d_points.allocate(points.size()));
    HVC_RETURN_IF_ERROR(d_out.allocate(points.size()));
    HVC_CUDA_RETURN_IF_ERROR(cudaMemcpy(d_volume.ptr, volume.data(), volume.size() * sizeof(float),
                                        cudaMemcpyHostToDevice));
    HVC_CUDA_RETURN_IF_ERROR(cudaMemcpy(d_points.ptr, points.data(), points.size() * sizeof(Vec3f),
                                        cudaMemcpyHostToDevice));
    const int count = static_cast<int>(points.size());
    const int block = 256;
    cuda::sample_points_kernel<<<(count + block - 1) / block, block>>>(
        d_volume.ptr, dims, d_points.ptr, d_out.ptr, count);
    HVC_CUDA_RETURN_IF_ERROR(cudaGetLastError());
    HVC_CUDA_RETURN_IF_ERROR(
        cudaMemcpy(out.data(), d_out.ptr, points.size() * sizeof(float), cudaMemcpyDeviceToHost));
    return ok_status();
  }

 private:
  cudaDeviceProp prop_;
};

}  // namespace

int cuda_device_count() {
  int count = 0;
  if (cudaGetDeviceCount(&count) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device" error
    return 0;
  }
  return count;
}

StatusOr<std::unique_ptr<Backend>> make_cuda_backend() {
  if (cuda_device_count() == 0) {
    return failed_precondition("the CUDA backend was asked for, but no CUDA device is present");
  }
  cudaDeviceProp prop{};
  HVC_CUDA_RETURN_IF_ERROR(cudaGetDeviceProperties(&prop, 0));
  HVC_CUDA_RETURN_IF_ERROR(cudaSetDevice(0));
  return std::unique_ptr<Backend>(std::make_unique<CudaBackend>(prop));
}

}  // namespace hvc
