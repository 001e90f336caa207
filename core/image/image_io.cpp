#include "core/image/image_io.h"

#include <png.h>
#include <turbojpeg.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "kernels/image/yuv420.h"

namespace hvc {
namespace {

int tj_subsampling(ChromaSubsampling s) {
  switch (s) {
    case ChromaSubsampling::k444:
      return TJSAMP_444;
    case ChromaSubsampling::k422:
      return TJSAMP_422;
    case ChromaSubsampling::k420:
      return TJSAMP_420;
  }
  return TJSAMP_420;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) {
      return false;
    }
  }
  return true;
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};

}  // namespace

StatusOr<ChromaSubsampling> parse_subsampling(const std::string& text) {
  if (text == "444") return ChromaSubsampling::k444;
  if (text == "422") return ChromaSubsampling::k422;
  if (text == "420") return ChromaSubsampling::k420;
  return invalid_argument("chroma subsampling must be 444, 422 or 420, not '" + text + "'");
}

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {}
JpegEncoder::~JpegEncoder() {
  if (handle_ != nullptr) tjDestroy(static_cast<tjhandle>(handle_));
}

namespace {

Status check_jpeg_request(void* handle, int width, int height, int quality) {
  if (handle == nullptr) return internal_error("libjpeg-turbo: no compressor");
  if (width < 1 || height < 1) return invalid_argument("jpeg: empty image");
  if (quality < 1 || quality > 100) {
    return invalid_argument("jpeg quality must lie in 1..100, not " + std::to_string(quality));
  }
  return ok_status();
}

Status libjpeg_error(void* handle) {
  return internal_error(std::string("libjpeg-turbo: ") +
                        tjGetErrorStr2(static_cast<tjhandle>(handle)));
}

}  // namespace

Status JpegEncoder::encode(const std::uint8_t* rgb, int width, int height,
                           const JpegOptions& options, std::vector<std::uint8_t>& out) {
  HVC_RETURN_IF_ERROR(check_jpeg_request(handle_, width, height, options.quality));
  const int samp = tj_subsampling(options.subsampling);
  out.resize(tjBufSize(width, height, samp));
  unsigned char* dst = out.data();
  unsigned long size = static_cast<unsigned long>(out.size());
  // TJFLAG_NOREALLOC: write into our buffer (sized by tjBufSize), never reallocate it.
  if (tjCompress2(static_cast<tjhandle>(handle_), rgb, width, 0, height, TJPF_RGB, &dst, &size,
                  samp, options.quality, TJFLAG_NOREALLOC | TJFLAG_FASTDCT) != 0) {
    return libjpeg_error(handle_);
  }
  out.resize(size);
  return ok_status();
}

Status JpegEncoder::encode_yuv420(const std::uint8_t* planes, int width, int height, int quality,
                                  std::vector<std::uint8_t>& out) {
  HVC_RETURN_IF_ERROR(check_jpeg_request(handle_, width, height, quality));
  const Yuv420Layout l = yuv420_layout(width, height);
  // Our planes are libjpeg-turbo's 4:2:0 plane sizes, so the strides are the plane widths.
  if (tjPlaneWidth(0, width, TJSAMP_420) != l.luma_width ||
      tjPlaneHeight(1, height, TJSAMP_420) != l.chroma_height) {
    return internal_error("jpeg: libjpeg-turbo's 4:2:0 plane sizes differ from ours");
  }
  const unsigned char* src[3] = {planes, planes + l.luma_bytes(),
                                 planes + l.luma_bytes() + l.chroma_bytes()};
  const int strides[3] = {l.luma_width, l.chroma_width, l.chroma_width};
  out.resize(tjBufSize(width, height, TJSAMP_420));
  unsigned char* dst = out.data();
  unsigned long size = static_cast<unsigned long>(out.size());
  if (tjCompressFromYUVPlanes(static_cast<tjhandle>(handle_), src, width, strides, height,
                              TJSAMP_420, &dst, &size, quality,
                              TJFLAG_NOREALLOC | TJFLAG_FASTDCT) != 0) {
    return libjpeg_error(handle_);
  }
  out.resize(size);
  return ok_status();
}

StatusOr<std::vector<std::uint8_t>> encode_jpeg(const Rgb8Image& image,
                                                const JpegOptions& options) {
  JpegEncoder encoder;
  std::vector<std::uint8_t> out;
  HVC_RETURN_IF_ERROR(encoder.encode(image.pixels.data(), image.width, image.height, options, out));
  return out;
}

StatusOr<Rgb8Image> decode_jpeg(const std::uint8_t* data, std::size_t size) {
  std::unique_ptr<void, int (*)(tjhandle)> h(tjInitDecompress(), tjDestroy);
  if (!h) return internal_error("libjpeg-turbo: no decompressor");
  int w = 0, ht = 0, samp = 0, colourspace = 0;
  if (tjDecompressHeader3(h.get(), data, static_cast<unsigned long>(size), &w, &ht, &samp,
                          &colourspace) != 0) {
    return invalid_argument(std::string("not a JPEG image: ") + tjGetErrorStr2(h.get()));
  }
  Rgb8Image img;
  img.width = w;
  img.height = ht;
  img.pixels.resize(static_cast<std::size_t>(w) * ht * 3);
  if (tjDecompress2(h.get(), data, static_cast<unsigned long>(size), img.pixels.data(), w, 0, ht,
                    TJPF_RGB, 0) != 0) {
    return invalid_argument(std::string("broken JPEG image: ") + tjGetErrorStr2(h.get()));
  }
  return img;
}

Status write_png_file(const std::string& path, const Rgb8Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    return invalid_argument("png: image size does not match its pixels");
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.pixels.data(), 0, nullptr)) {
    return not_found("cannot write '" + path + "': " + png.message);
  }
  return ok_status();
}

StatusOr<Rgb8Image> read_png_file(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    return invalid_argument("cannot read PNG '" + path + "': " + png.message);
  }
  png.format = PNG_FORMAT_RGB;
  Rgb8Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.pixels.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.pixels.data(), 0, nullptr)) {
    png_image_free(&png);
    return invalid_argument("broken PNG '" + path + "': " + png.message);
  }
  return img;
}

Status write_binary_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return not_found("cannot write '" + path + "'");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) return internal_error("write to '" + path + "' failed");
  return ok_status();
}

StatusOr<std::vector<std::uint8_t>> read_binary_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return not_found("cannot open '" + path + "'");
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(f)),
                                   std::istreambuf_iterator<char>());
}

Status write_image_file(const std::string& path, const Rgb8Image& image, const JpegOptions& jpeg) {
  if (ends_with(path, ".png")) return write_png_file(path, image);
  if (ends_with(path, ".jpg") || ends_with(path, ".jpeg")) {
    HVC_ASSIGN_OR_RETURN(const auto bytes, encode_jpeg(image, jpeg));
    return write_binary_file(path, bytes);
  }
  return invalid_argument("output '" + path + "' must end in .png, .jpg or .jpeg");
}

}  // namespace hvc
