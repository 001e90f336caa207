// One probe of a scene made audible: measures the probe at scene time t (ray cast against the
// atom spheres), maps the length to pitch, steers the string's glide and re-plucks it on the
// events the scene names. An AudioStream wraps it with the Opus encoder and stamps every packet
// with the scene time and sample position it starts at, so clients line sound up with frames.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/audio/opus_codec.h"
#include "core/audio/probe.h"
#include "core/audio/string_voice.h"
#include "core/scene/scene.h"

namespace hvc {

struct ProbeSound {
  double scene_time = 0.0;
  double length_bohr = 0.0;
  double pitch_hz = 0.0;
  bool plucked = false;
};

class ProbeSonifier {
 public:
  // sample_rate: 0 keeps the scene's; the Opus path asks for 48000.
  static StatusOr<std::unique_ptr<ProbeSonifier>> create(std::shared_ptr<const Scene> scene,
                                                         const ProbeTarget& probe,
                                                         int sample_rate = 0);

  // Measures at scene time t and steers the voice; the first update plucks.
  StatusOr<ProbeSound> update(double time);
  void render(float* out, int n) { voice_.render(out, n); }
  const SoundParams& params() const { return voice_.params(); }
  const ProbeTarget& probe() const { return probe_; }
  const StringVoice& voice() const { return voice_; }

 private:
  ProbeSonifier(std::shared_ptr<const Scene> scene, const ProbeTarget& probe,
                const SoundParams& params);

  std::shared_ptr<const Scene> scene_;
  ProbeTarget probe_;
  StringVoice voice_;
  std::optional<double> plucked_length_;
  int plucked_frame_ = -1;
};

// The probe resolved from a scene probe id, or from "bond:A-B" / "ray:..." on the scene's
// molecule.
StatusOr<ProbeTarget> find_or_parse_probe(const Scene& scene, const std::string& text);

struct AudioPacket {
  std::vector<std::uint8_t> opus;
  std::uint64_t first_sample = 0;  // 48 kHz samples since the stream began
  int samples = 0;
  double scene_time = 0.0;  // scene time at the packet's first sample
  double length_bohr = 0.0, pitch_hz = 0.0;
};

class AudioStream {
 public:
  static StatusOr<std::unique_ptr<AudioStream>> create(std::shared_ptr<const Scene> scene,
                                                       const ProbeTarget& probe, int frame_ms = 20);
  // The next packet, the probe measured at scene time t.
  StatusOr<AudioPacket> next(double scene_time);
  int frame_samples() const { return encoder_->frame_samples(); }
  int pre_skip() const { return encoder_->lookahead(); }
  const ProbeSonifier& sonifier() const { return *sonifier_; }

 private:
  std::unique_ptr<ProbeSonifier> sonifier_;
  std::unique_ptr<OpusPacketEncoder> encoder_;
  std::vector<float> pcm_;
  std::uint64_t position_ = 0;
};

}  // namespace hvc
