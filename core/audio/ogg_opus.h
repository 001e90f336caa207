// Ogg Opus files (RFC 7845) written and read with libogg: an OpusHead page (version 1, channel
// count, pre-skip, input rate, mapping family 0), an OpusTags page, then the audio packets with
// granule positions counted in 48 kHz samples from the start of the stream, pre-skip included.
// The last page carries end-of-stream and a granule position that trims the final packet to
// the real length, so players stop exactly where the audio does. Standard tools (opusinfo,
// opusdec) read what this writes. Depends on libogg only, so thin clients can save streams.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/util/status.h"

namespace hvc {

class OggOpusWriter {
 public:
  // pre_skip: the encoder's lookahead, 48 kHz samples; input_rate: the source's rate (metadata).
  OggOpusWriter(int channels, int pre_skip, int input_rate, std::uint32_t serial = 0x68766361);
  ~OggOpusWriter();
  OggOpusWriter(const OggOpusWriter&) = delete;
  OggOpusWriter& operator=(const OggOpusWriter&) = delete;

  // One Opus packet holding `samples` samples at 48 kHz.
  Status add_packet(const std::uint8_t* data, std::size_t size, int samples);
  // Ends the stream; `valid_samples` (48 kHz, pre-skip excluded) trims the last packet. Pass a
  // negative count to keep every packet's samples. The packets must hold pre_skip +
  // valid_samples samples in all: the encoder's lookahead delays the audio by pre_skip.
  Status finish(std::int64_t valid_samples = -1);
  // The bytes written so far (whole pages); take_bytes hands them over for streaming.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t> take_bytes();
  bool finished() const { return finished_; }

 private:
  struct State;
  Status write_pending(bool last, std::int64_t granule);
  std::unique_ptr<State> state_;
  std::vector<std::uint8_t> bytes_;
  std::vector<std::uint8_t> pending_;
  int pending_samples_ = 0;
  bool have_pending_ = false, finished_ = false;
  int pre_skip_;
  std::int64_t granule_ = 0;
  std::int64_t packet_number_ = 0;
};

struct OggOpusStream {
  int version = 0, channels = 0, pre_skip = 0;
  std::uint32_t input_rate = 0;
  std::string vendor;
  std::vector<std::vector<std::uint8_t>> packets;
  std::vector<std::int64_t> page_granules;  // granule position of each audio page
  std::int64_t final_granule = -1;
  bool saw_end_of_stream = false;
};

// Parses an Ogg Opus stream (one logical stream); errors name what is malformed.
StatusOr<OggOpusStream> read_ogg_opus(const std::vector<std::uint8_t>& bytes);

}  // namespace hvc
