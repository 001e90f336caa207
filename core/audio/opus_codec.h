// libopus at 48 kHz in fixed frames (20 ms by default), mono or stereo: the encoder the audio
// streams use and the decoder tests and clients check them with.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/util/status.h"

namespace hvc {

class OpusPacketEncoder {
 public:
  // frame_ms: 10 or 20. bitrate in bits/s.
  static StatusOr<std::unique_ptr<OpusPacketEncoder>> create(int channels = 1, int frame_ms = 20,
                                                             int bitrate = 64000);
  ~OpusPacketEncoder();
  int frame_samples() const { return frame_samples_; }  // per channel, 48 kHz
  int lookahead() const { return lookahead_; }          // the Ogg pre-skip, 48 kHz samples
  int channels() const { return channels_; }
  // Encodes exactly frame_samples() samples (interleaved) into one packet.
  Status encode(const float* pcm, std::vector<std::uint8_t>& packet);

 private:
  OpusPacketEncoder() = default;
  void* encoder_ = nullptr;
  int frame_samples_ = 960, lookahead_ = 0, channels_ = 1;
};

class OpusPacketDecoder {
 public:
  static StatusOr<std::unique_ptr<OpusPacketDecoder>> create(int channels = 1);
  ~OpusPacketDecoder();
  // Appends the packet's samples (interleaved float) to pcm.
  Status decode(const std::uint8_t* data, std::size_t size, std::vector<float>& pcm);

 private:
  OpusPacketDecoder() = default;
  void* decoder_ = nullptr;
  int channels_ = 1;
};

// Decodes a whole Ogg Opus file's packets and applies the pre-skip and end trimming, as a
// player does: the result has exactly the stream's real length.
StatusOr<std::vector<float>> decode_ogg_opus(const std::vector<std::uint8_t>& bytes);

// 16-bit PCM WAV.
std::vector<std::uint8_t> encode_wav(const std::vector<float>& samples, int channels, int rate);

}  // namespace hvc
