// nvJPEG's baseline encoder, loaded at run time: the GPU host's CUDA runtime has libnvjpeg, the
// build machine's may not, so the build never needs its header or library, and a server where
// it is missing says so once and encodes on the CPU. Only the few calls the encoder uses are
// declared here (their C signatures from NVIDIA's nvJPEG reference); the types stay opaque.
// Built with the CUDA backend only.
#pragma once

#include <cuda_runtime_api.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/util/status.h"
#include "kernels/image/yuv420.h"

namespace hvc {

struct NvjpegApi;  // the resolved entry points (nvjpeg_library.cpp)

class NvjpegEncoder;

// The loaded library and one handle, shared by every encoder (nvJPEG's handle is shared across
// threads; each encoder keeps its own state and parameters).
class NvjpegLibrary : public std::enable_shared_from_this<NvjpegLibrary> {
 public:
  // Loads the first of `candidates` that opens (default: libnvjpeg.so.13, .12, .so) and makes
  // the handle; an error names what was tried and why it failed.
  static StatusOr<std::shared_ptr<NvjpegLibrary>> load(
      const std::vector<std::string>& candidates = {});
  ~NvjpegLibrary();
  NvjpegLibrary(const NvjpegLibrary&) = delete;
  NvjpegLibrary& operator=(const NvjpegLibrary&) = delete;

  const std::string& file() const { return file_; }  // the library that was opened
  // An encoder whose work runs on `stream`.
  StatusOr<std::unique_ptr<NvjpegEncoder>> make_encoder(cudaStream_t stream);

 private:
  friend class NvjpegEncoder;
  NvjpegLibrary() = default;
  void* dl_ = nullptr;
  std::unique_ptr<NvjpegApi> api_;
  void* handle_ = nullptr;  // nvjpegHandle_t
  std::string file_;
};

// One encoder state and parameter set: a render slot's, used by one thread at a time.
class NvjpegEncoder {
 public:
  ~NvjpegEncoder();
  NvjpegEncoder(const NvjpegEncoder&) = delete;
  NvjpegEncoder& operator=(const NvjpegEncoder&) = delete;

  // Queues the encode of 4:2:0 planes in device memory, laid out as kernels/image/yuv420.h
  // makes them, on the encoder's stream.
  Status encode_yuv420(const std::uint8_t* device_planes, const Yuv420Layout& layout, int quality);
  // Waits for the encode and copies the bitstream into `out` (resized to its length).
  Status retrieve(std::vector<std::uint8_t>& out);

 private:
  friend class NvjpegLibrary;
  NvjpegEncoder(std::shared_ptr<NvjpegLibrary> library, cudaStream_t stream)
      : library_(std::move(library)), stream_(stream) {}
  Status check(int status, const char* call) const;

  std::shared_ptr<NvjpegLibrary> library_;
  cudaStream_t stream_;
  void* state_ = nullptr;   // nvjpegEncoderState_t
  void* params_ = nullptr;  // nvjpegEncoderParams_t
  int quality_ = -1;        // the quality params_ holds
};

}  // namespace hvc
