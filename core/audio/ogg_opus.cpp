#include "core/audio/ogg_opus.h"

#include <ogg/ogg.h>

#include <cstring>

namespace hvc {
namespace {

void put_le(std::vector<std::uint8_t>& v, std::uint64_t x, int bytes) {
  for (int i = 0; i < bytes; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}

std::uint64_t get_le(const std::uint8_t* p, int bytes) {
  std::uint64_t x = 0;
  for (int i = 0; i < bytes; ++i) x |= std::uint64_t(p[i]) << (8 * i);
  return x;
}

constexpr char kVendor[] = "hvcast";

}  // namespace

struct OggOpusWriter::State {
  ogg_stream_state stream;
};

OggOpusWriter::OggOpusWriter(int channels, int pre_skip, int input_rate, std::uint32_t serial)
    : state_(std::make_unique<State>()), pre_skip_(pre_skip) {
  ogg_stream_init(&state_->stream, static_cast<int>(serial));
  auto emit = [&](std::vector<std::uint8_t>& payload, bool bos) {
    ogg_packet p{};
    p.packet = payload.data();
    p.bytes = static_cast<long>(payload.size());
    p.b_o_s = bos ? 1 : 0;
    p.granulepos = 0;
    p.packetno = packet_number_++;
    ogg_stream_packetin(&state_->stream, &p);
    ogg_page page;
    while (ogg_stream_flush(&state_->stream, &page) != 0) {  // each header on its own page
      bytes_.insert(bytes_.end(), page.header, page.header + page.header_len);
      bytes_.insert(bytes_.end(), page.body, page.body + page.body_len);
    }
  };
  std::vector<std::uint8_t> head = {'O', 'p', 'u', 's', 'H',
                                    'e', 'a', 'd', 1,   static_cast<std::uint8_t>(channels)};
  put_le(head, static_cast<std::uint64_t>(pre_skip), 2);
  put_le(head, static_cast<std::uint64_t>(input_rate), 4);
  put_le(head, 0, 2);  // output gain
  head.push_back(0);   // channel mapping family 0: mono or stereo
  emit(head, true);
  std::vector<std::uint8_t> tags = {'O', 'p', 'u', 's', 'T', 'a', 'g', 's'};
  put_le(tags, sizeof kVendor - 1, 4);
  tags.insert(tags.end(), kVendor, kVendor + sizeof kVendor - 1);
  put_le(tags, 0, 4);  // no user comments
  emit(tags, false);
  granule_ = 0;  // granules count decoded samples, the pre-skip among them
}

OggOpusWriter::~OggOpusWriter() { ogg_stream_clear(&state_->stream); }

Status OggOpusWriter::write_pending(bool last, std::int64_t granule) {
  ogg_packet p{};
  p.packet = pending_.data();
  p.bytes = static_cast<long>(pending_.size());
  p.e_o_s = last ? 1 : 0;
  p.granulepos = granule;
  p.packetno = packet_number_++;
  if (ogg_stream_packetin(&state_->stream, &p) != 0) return internal_error("libogg: packetin");
  ogg_page page;
  // A page about every second of audio keeps seeking cheap; the last is flushed.
  while (last ? ogg_stream_flush(&state_->stream, &page) != 0
              : ogg_stream_pageout_fill(&state_->stream, &page, 4096) != 0) {
    bytes_.insert(bytes_.end(), page.header, page.header + page.header_len);
    bytes_.insert(bytes_.end(), page.body, page.body + page.body_len);
  }
  have_pending_ = false;
  return ok_status();
}

Status OggOpusWriter::add_packet(const std::uint8_t* data, std::size_t size, int samples) {
  if (finished_) return failed_precondition("ogg: the stream is finished");
  if (size == 0 || samples <= 0) return invalid_argument("ogg: empty Opus packet");
  // One packet is held back so the true last one can carry end-of-stream.
  if (have_pending_) HVC_RETURN_IF_ERROR(write_pending(false, granule_));
  pending_.assign(data, data + size);
  pending_samples_ = samples;
  granule_ += samples;
  have_pending_ = true;
  return ok_status();
}

Status OggOpusWriter::finish(std::int64_t valid_samples) {
  if (finished_) return ok_status();
  finished_ = true;
  if (!have_pending_) return ok_status();
  std::int64_t end = granule_;
  if (valid_samples >= 0) {
    // End trimming (RFC 7845 4.4): the last granule says how many samples are real, and may
    // not lie before the start of the last packet.
    end = std::min<std::int64_t>(granule_, pre_skip_ + valid_samples);
    end = std::max<std::int64_t>(end, granule_ - pending_samples_);
  }
  return write_pending(true, end);
}

std::vector<std::uint8_t> OggOpusWriter::take_bytes() {
  std::vector<std::uint8_t> out;
  out.swap(bytes_);
  return out;
}

StatusOr<OggOpusStream> read_ogg_opus(const std::vector<std::uint8_t>& bytes) {
  ogg_sync_state sync;
  ogg_sync_init(&sync);
  ogg_stream_state stream;
  bool stream_open = false;
  OggOpusStream out;
  Status error = ok_status();
  char* buffer = ogg_sync_buffer(&sync, static_cast<long>(bytes.size()));
  std::memcpy(buffer, bytes.data(), bytes.size());
  ogg_sync_wrote(&sync, static_cast<long>(bytes.size()));
  ogg_page page;
  int packet_index = 0;
  while (error.ok() && ogg_sync_pageout(&sync, &page) == 1) {
    if (!stream_open) {
      ogg_stream_init(&stream, ogg_page_serialno(&page));
      stream_open = true;
    }
    if (ogg_stream_pagein(&stream, &page) != 0) {
      error = invalid_argument("ogg: a page of another stream or a broken page");
      break;
    }
    if (packet_index >= 2) out.page_granules.push_back(ogg_page_granulepos(&page));
    ogg_packet p;
    while (ogg_stream_packetout(&stream, &p) == 1) {
      const std::uint8_t* d = p.packet;
      if (packet_index == 0) {
        if (p.bytes < 19 || std::memcmp(d, "OpusHead", 8) != 0) {
          error = invalid_argument("ogg: the first packet is not an OpusHead");
          break;
        }
        out.version = d[8];
        out.channels = d[9];
        out.pre_skip = static_cast<int>(get_le(d + 10, 2));
        out.input_rate = static_cast<std::uint32_t>(get_le(d + 12, 4));
      } else if (packet_index == 1) {
        if (p.bytes < 16 || std::memcmp(d, "OpusTags", 8) != 0) {
          error = invalid_argument("ogg: the second packet is not OpusTags");
          break;
        }
        const std::uint64_t n = get_le(d + 8, 4);
        if (12 + n > static_cast<std::uint64_t>(p.bytes)) {
          error = invalid_argument("ogg: OpusTags vendor string runs past the packet");
          break;
        }
        out.vendor.assign(reinterpret_cast<const char*>(d + 12), n);
      } else {
        out.packets.emplace_back(d, d + p.bytes);
        if (p.e_o_s) out.saw_end_of_stream = true;
        if (p.granulepos >= 0) out.final_granule = p.granulepos;
      }
      ++packet_index;
    }
  }
  if (stream_open) ogg_stream_clear(&stream);
  ogg_sync_clear(&sync);
  if (!error.ok()) return error;
  if (packet_index < 2) return invalid_argument("ogg: no Opus headers found");
  return out;
}

}  // namespace hvc
