#include "core/audio/opus_codec.h"

#include <opus.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/audio/ogg_opus.h"

namespace hvc {

StatusOr<std::unique_ptr<OpusPacketEncoder>> OpusPacketEncoder::create(int channels, int frame_ms,
                                                                       int bitrate) {
  if (channels != 1 && channels != 2) return invalid_argument("opus: 1 or 2 channels");
  if (frame_ms != 10 && frame_ms != 20) return invalid_argument("opus: frames of 10 or 20 ms");
  int err = 0;
  OpusEncoder* enc = opus_encoder_create(48000, channels, OPUS_APPLICATION_AUDIO, &err);
  if (err != OPUS_OK || enc == nullptr) {
    return internal_error(std::string("opus_encoder_create: ") + opus_strerror(err));
  }
  std::unique_ptr<OpusPacketEncoder> e(new OpusPacketEncoder());
  e->encoder_ = enc;
  e->channels_ = channels;
  e->frame_samples_ = 48 * frame_ms;
  opus_encoder_ctl(enc, OPUS_SET_BITRATE(bitrate));
  opus_int32 lookahead = 0;
  opus_encoder_ctl(enc, OPUS_GET_LOOKAHEAD(&lookahead));
  e->lookahead_ = lookahead;
  return e;
}

OpusPacketEncoder::~OpusPacketEncoder() {
  if (encoder_ != nullptr) opus_encoder_destroy(static_cast<OpusEncoder*>(encoder_));
}

Status OpusPacketEncoder::encode(const float* pcm, std::vector<std::uint8_t>& packet) {
  packet.resize(4000);  // libopus's recommended maximum packet size
  const opus_int32 n = opus_encode_float(static_cast<OpusEncoder*>(encoder_), pcm, frame_samples_,
                                         packet.data(), static_cast<opus_int32>(packet.size()));
  if (n < 0) return internal_error(std::string("opus_encode_float: ") + opus_strerror(n));
  packet.resize(static_cast<std::size_t>(n));
  return ok_status();
}

StatusOr<std::unique_ptr<OpusPacketDecoder>> OpusPacketDecoder::create(int channels) {
  int err = 0;
  OpusDecoder* dec = opus_decoder_create(48000, channels, &err);
  if (err != OPUS_OK || dec == nullptr) {
    return internal_error(std::string("opus_decoder_create: ") + opus_strerror(err));
  }
  std::unique_ptr<OpusPacketDecoder> d(new OpusPacketDecoder());
  d->decoder_ = dec;
  d->channels_ = channels;
  return d;
}

OpusPacketDecoder::~OpusPacketDecoder() {
  if (decoder_ != nullptr) opus_decoder_destroy(static_cast<OpusDecoder*>(decoder_));
}

Status OpusPacketDecoder::decode(const std::uint8_t* data, std::size_t size,
                                 std::vector<float>& pcm) {
  float buffer[5760 * 2];  // 120 ms, the longest Opus packet
  const int n = opus_decode_float(static_cast<OpusDecoder*>(decoder_), data,
                                  static_cast<opus_int32>(size), buffer, 5760, 0);
  if (n < 0) return invalid_argument(std::string("opus_decode_float: ") + opus_strerror(n));
  const std::size_t old = pcm.size();
  pcm.resize(old + static_cast<std::size_t>(n * channels_));
  std::copy(buffer, buffer + n * channels_, pcm.data() + old);
  return ok_status();
}

StatusOr<std::vector<float>> decode_ogg_opus(const std::vector<std::uint8_t>& bytes) {
  HVC_ASSIGN_OR_RETURN(const OggOpusStream s, read_ogg_opus(bytes));
  HVC_ASSIGN_OR_RETURN(auto decoder, OpusPacketDecoder::create(s.channels));
  std::vector<float> pcm;
  for (const auto& p : s.packets) HVC_RETURN_IF_ERROR(decoder->decode(p.data(), p.size(), pcm));
  const std::size_t ch = static_cast<std::size_t>(s.channels);
  std::size_t end = pcm.size() / ch;
  if (s.final_granule >= 0) end = std::min(end, static_cast<std::size_t>(s.final_granule));
  const std::size_t begin = std::min(end, static_cast<std::size_t>(s.pre_skip));
  pcm.resize(end * ch);
  pcm.erase(pcm.begin(), pcm.begin() + static_cast<long>(begin * ch));
  return pcm;
}

std::vector<std::uint8_t> encode_wav(const std::vector<float>& samples, int channels, int rate) {
  std::vector<std::uint8_t> out;
  out.reserve(44 + samples.size() * 2);
  auto put = [&](std::uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  auto tag = [&](const char* t) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(t[i]));
  };
  const std::uint32_t data_bytes = static_cast<std::uint32_t>(samples.size() * 2);
  tag("RIFF");
  put(36 + data_bytes, 4);
  tag("WAVE");
  tag("fmt ");
  put(16, 4);
  put(1, 2);  // PCM
  put(static_cast<std::uint32_t>(channels), 2);
  put(static_cast<std::uint32_t>(rate), 4);
  put(static_cast<std::uint32_t>(rate * channels * 2), 4);
  put(static_cast<std::uint32_t>(channels * 2), 2);
  put(16, 2);
  tag("data");
  put(data_bytes, 4);
  for (float s : samples) {
    const float c = std::isfinite(s) ? std::clamp(s, -1.0f, 1.0f) : 0.0f;
    put(static_cast<std::uint32_t>(static_cast<std::int16_t>(std::lround(c * 32767.0f))) & 0xffff,
        2);
  }
  return out;
}

}  // namespace hvc
