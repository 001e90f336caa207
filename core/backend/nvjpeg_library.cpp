#include "core/backend/nvjpeg_library.h"

#include <dlfcn.h>

#include <cstddef>

#include "core/backend/cuda_check.h"

namespace hvc {

// nvJPEG's C interface as far as the encoder uses it. Handles, states and parameters are
// pointers to opaque structs; statuses are an enum (0 is success); nvjpegImage_t is four plane
// pointers and four pitches; NVJPEG_CSS_420 is 2.
namespace {
using NvjpegStatus = int;
constexpr NvjpegStatus kNvjpegSuccess = 0;
constexpr int kNvjpegChroma420 = 2;
constexpr int kNvjpegMaxComponents = 4;
struct NvjpegImage {
  unsigned char* channel[kNvjpegMaxComponents];
  std::size_t pitch[kNvjpegMaxComponents];
};

const char* nvjpeg_status_name(int status) {
  switch (status) {
    case 1:
      return "not initialized";
    case 2:
      return "invalid parameter";
    case 3:
      return "bad JPEG";
    case 4:
      return "JPEG not supported";
    case 5:
      return "allocator failure";
    case 6:
      return "execution failed";
    case 7:
      return "architecture mismatch";
    case 8:
      return "internal error";
    case 9:
      return "implementation not supported";
    case 10:
      return "incomplete bitstream";
    default:
      return "unknown status";
  }
}
}  // namespace

struct NvjpegApi {
  NvjpegStatus (*create_simple)(void** handle);
  NvjpegStatus (*destroy)(void* handle);
  NvjpegStatus (*state_create)(void* handle, void** state, cudaStream_t stream);
  NvjpegStatus (*state_destroy)(void* state);
  NvjpegStatus (*params_create)(void* handle, void** params, cudaStream_t stream);
  NvjpegStatus (*params_destroy)(void* params);
  NvjpegStatus (*params_set_quality)(void* params, int quality, cudaStream_t stream);
  NvjpegStatus (*params_set_sampling)(void* params, int chroma, cudaStream_t stream);
  NvjpegStatus (*encode_yuv)(void* handle, void* state, const void* params,
                             const NvjpegImage* source, int chroma, int width, int height,
                             cudaStream_t stream);
  NvjpegStatus (*retrieve_bitstream)(void* handle, void* state, unsigned char* data,
                                     std::size_t* length, cudaStream_t stream);
};

namespace {
template <typename Fn>
bool resolve(void* dl, const char* symbol, Fn& fn) {
  fn = reinterpret_cast<Fn>(dlsym(dl, symbol));
  return fn != nullptr;
}
}  // namespace

StatusOr<std::shared_ptr<NvjpegLibrary>> NvjpegLibrary::load(
    const std::vector<std::string>& candidates) {
  const std::vector<std::string> names =
      candidates.empty()
          ? std::vector<std::string>{"libnvjpeg.so.13", "libnvjpeg.so.12", "libnvjpeg.so"}
          : candidates;
  std::shared_ptr<NvjpegLibrary> lib(new NvjpegLibrary());
  std::string tried;
  for (const std::string& name : names) {
    lib->dl_ = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib->dl_ != nullptr) {
      lib->file_ = name;
      break;
    }
    const char* why = dlerror();
    tried += (tried.empty() ? "" : "; ") + (why != nullptr ? std::string(why) : name);
  }
  if (lib->dl_ == nullptr) return unavailable("nvJPEG not found: " + tried);

  auto api = std::make_unique<NvjpegApi>();
  struct Entry {
    const char* symbol;
    bool found;
  };
  const Entry entries[] = {
      {"nvjpegCreateSimple", resolve(lib->dl_, "nvjpegCreateSimple", api->create_simple)},
      {"nvjpegDestroy", resolve(lib->dl_, "nvjpegDestroy", api->destroy)},
      {"nvjpegEncoderStateCreate",
       resolve(lib->dl_, "nvjpegEncoderStateCreate", api->state_create)},
      {"nvjpegEncoderStateDestroy",
       resolve(lib->dl_, "nvjpegEncoderStateDestroy", api->state_destroy)},
      {"nvjpegEncoderParamsCreate",
       resolve(lib->dl_, "nvjpegEncoderParamsCreate", api->params_create)},
      {"nvjpegEncoderParamsDestroy",
       resolve(lib->dl_, "nvjpegEncoderParamsDestroy", api->params_destroy)},
      {"nvjpegEncoderParamsSetQuality",
       resolve(lib->dl_, "nvjpegEncoderParamsSetQuality", api->params_set_quality)},
      {"nvjpegEncoderParamsSetSamplingFactors",
       resolve(lib->dl_, "nvjpegEncoderParamsSetSamplingFactors", api->params_set_sampling)},
      {"nvjpegEncodeYUV", resolve(lib->dl_, "nvjpegEncodeYUV", api->encode_yuv)},
      {"nvjpegEncodeRetrieveBitstream",
       resolve(lib->dl_, "nvjpegEncodeRetrieveBitstream", api->retrieve_bitstream)},
  };
  for (const Entry& e : entries) {
    if (!e.found) return unavailable(lib->file_ + " has no " + e.symbol);
  }
  lib->api_ = std::move(api);
  const NvjpegStatus made = lib->api_->create_simple(&lib->handle_);
  if (made != kNvjpegSuccess) {
    lib->handle_ = nullptr;
    return unavailable(std::string("nvjpegCreateSimple failed: ") + nvjpeg_status_name(made));
  }
  return lib;
}

NvjpegLibrary::~NvjpegLibrary() {
  if (handle_ != nullptr) api_->destroy(handle_);
  if (dl_ != nullptr) dlclose(dl_);
}

StatusOr<std::unique_ptr<NvjpegEncoder>> NvjpegLibrary::make_encoder(cudaStream_t stream) {
  std::unique_ptr<NvjpegEncoder> e(new NvjpegEncoder(shared_from_this(), stream));
  HVC_RETURN_IF_ERROR(
      e->check(api_->state_create(handle_, &e->state_, stream), "nvjpegEncoderStateCreate"));
  HVC_RETURN_IF_ERROR(
      e->check(api_->params_create(handle_, &e->params_, stream), "nvjpegEncoderParamsCreate"));
  HVC_RETURN_IF_ERROR(e->check(api_->params_set_sampling(e->params_, kNvjpegChroma420, stream),
                               "nvjpegEncoderParamsSetSamplingFactors"));
  return e;
}

NvjpegEncoder::~NvjpegEncoder() {
  const NvjpegApi& api = *library_->api_;
  if (params_ != nullptr) api.params_destroy(params_);
  if (state_ != nullptr) api.state_destroy(state_);
}

Status NvjpegEncoder::check(int status, const char* call) const {
  if (status == kNvjpegSuccess) return ok_status();
  return internal_error(std::string(call) + " failed: " + nvjpeg_status_name(status) + " (" +
                        std::to_string(status) + ")");
}

Status NvjpegEncoder::encode_yuv420(const std::uint8_t* device_planes, const Yuv420Layout& l,
                                    int quality) {
  const NvjpegApi& api = *library_->api_;
  if (quality != quality_) {
    HVC_RETURN_IF_ERROR(
        check(api.params_set_quality(params_, quality, stream_), "nvjpegEncoderParamsSetQuality"));
    quality_ = quality;
  }
  auto* planes = const_cast<unsigned char*>(device_planes);
  NvjpegImage source{};
  source.channel[0] = planes;
  source.pitch[0] = static_cast<std::size_t>(l.luma_width);
  source.channel[1] = planes + l.luma_bytes();
  source.pitch[1] = static_cast<std::size_t>(l.chroma_width);
  source.channel[2] = planes + l.luma_bytes() + l.chroma_bytes();
  source.pitch[2] = static_cast<std::size_t>(l.chroma_width);
  return check(api.encode_yuv(library_->handle_, state_, params_, &source, kNvjpegChroma420,
                              l.width, l.height, stream_),
               "nvjpegEncodeYUV");
}

Status NvjpegEncoder::retrieve(std::vector<std::uint8_t>& out) {
  const NvjpegApi& api = *library_->api_;
  std::size_t length = 0;
  HVC_RETURN_IF_ERROR(
      check(api.retrieve_bitstream(library_->handle_, state_, nullptr, &length, stream_),
            "nvjpegEncodeRetrieveBitstream"));
  // NVIDIA's samples wait on the stream between asking the length and copying the bytes.
  HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(stream_));
  out.resize(length);
  HVC_RETURN_IF_ERROR(
      check(api.retrieve_bitstream(library_->handle_, state_, out.data(), &length, stream_),
            "nvjpegEncodeRetrieveBitstream"));
  HVC_CUDA_RETURN_IF_ERROR(cudaStreamSynchronize(stream_));
  out.resize(length);
  return ok_status();
}

}  // namespace hvc
