// 8-bit RGB images and their files: PNG (libpng, lossless) and JPEG (libjpeg-turbo), both ways.
// Decoders refuse broken input with a message; they never read past the buffer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace hvc {

struct Rgb8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 3, top row first
};

enum class ChromaSubsampling { k444, k422, k420 };
// "444", "422", "420".
StatusOr<ChromaSubsampling> parse_subsampling(const std::string& text);

struct JpegOptions {
  int quality = 90;  // 1..100
  ChromaSubsampling subsampling = ChromaSubsampling::k420;
};

// A JPEG encoder holding libjpeg-turbo's handle, reusable across frames; one per thread.
class JpegEncoder {
 public:
  JpegEncoder();
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;
  // Encodes into `out` (resized to the JPEG's length).
  Status encode(const std::uint8_t* rgb, int width, int height, const JpegOptions& options,
                std::vector<std::uint8_t>& out);
  // Encodes 4:2:0 from JFIF YCbCr planes laid out as kernels/image/yuv420.h makes them (what a
  // backend returns as RenderOutput::yuv420): no colour conversion or downsampling here.
  Status encode_yuv420(const std::uint8_t* planes, int width, int height, int quality,
                       std::vector<std::uint8_t>& out);

 private:
  void* handle_;
};

StatusOr<std::vector<std::uint8_t>> encode_jpeg(const Rgb8Image& image, const JpegOptions& options);
StatusOr<Rgb8Image> decode_jpeg(const std::uint8_t* data, std::size_t size);

Status write_png_file(const std::string& path, const Rgb8Image& image);
StatusOr<Rgb8Image> read_png_file(const std::string& path);

Status write_binary_file(const std::string& path, const std::vector<std::uint8_t>& bytes);
StatusOr<std::vector<std::uint8_t>> read_binary_file(const std::string& path);

// By the file's extension: .png or .jpg/.jpeg; anything else is an error naming the path.
Status write_image_file(const std::string& path, const Rgb8Image& image,
                        const JpegOptions& jpeg = {});

}  // namespace hvc
