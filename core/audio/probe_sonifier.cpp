#include "core/audio/probe_sonifier.h"

#include <cmath>

namespace hvc {

ProbeSonifier::ProbeSonifier(std::shared_ptr<const Scene> scene, const ProbeTarget& probe,
                             const SoundParams& params)
    : scene_(std::move(scene)), probe_(probe), voice_(params) {}

StatusOr<std::unique_ptr<ProbeSonifier>> ProbeSonifier::create(std::shared_ptr<const Scene> scene,
                                                               const ProbeTarget& probe,
                                                               int sample_rate) {
  SoundParams p = scene->sound;
  if (sample_rate != 0) {
    if (sample_rate != 44100 && sample_rate != 48000 && sample_rate != 96000) {
      return invalid_argument("sample rate must be 44100, 48000 or 96000 Hz");
    }
    p.sample_rate = sample_rate;
  }
  return std::unique_ptr<ProbeSonifier>(new ProbeSonifier(std::move(scene), probe, p));
}

StatusOr<ProbeSound> ProbeSonifier::update(double time) {
  HVC_ASSIGN_OR_RETURN(const std::vector<Atom> atoms, scene_->series->atoms_at(time));
  HVC_ASSIGN_OR_RETURN(const ProbeMeasurement m,
                       measure_probe(probe_, atoms, scene_->atom_radius_scale));
  HVC_ASSIGN_OR_RETURN(const double hz, pitch_for_length(voice_.params(), m.length_bohr));
  HVC_ASSIGN_OR_RETURN(const FrameBracket b, scene_->series->bracket(time));
  const int frame = b.weight < 0.5 ? b.lo : b.hi;
  voice_.set_pitch(hz);
  bool pluck = !plucked_length_.has_value();
  switch (voice_.params().repluck) {
    case hvcast::v1::Sound::ON_PROBE_CHANGE:
      pluck = pluck ||
              std::fabs(m.length_bohr - *plucked_length_) >= voice_.params().repluck_change_bohr;
      break;
    case hvcast::v1::Sound::SUSTAIN:
      break;
    default:  // ON_FRAME
      pluck = pluck || frame != plucked_frame_;
      break;
  }
  if (pluck) {
    voice_.pluck();
    plucked_length_ = m.length_bohr;
    plucked_frame_ = frame;
  }
  return ProbeSound{time, m.length_bohr, hz, pluck};
}

StatusOr<ProbeTarget> find_or_parse_probe(const Scene& scene, const std::string& text) {
  if (const ProbeTarget* p = scene.find_probe(text)) return *p;
  if (text.rfind("bond:", 0) != 0 && text.rfind("ray:", 0) != 0) {
    std::string known;
    for (const ProbeTarget& p : scene.probes) known += (known.empty() ? "" : ", ") + p.id;
    return not_found("scene '" + scene.name + "' has no probe " + quote_input(text) +
                     " (probes: " + (known.empty() ? "none" : known) +
                     "; or give bond:A-B or ray:X,Y,Z:DX,DY,DZ)");
  }
  HVC_ASSIGN_OR_RETURN(const hvcast::v1::Probe spec, parse_probe_arg(text));
  return resolve_probe(spec, scene.series->frame(0).atoms);
}

StatusOr<std::unique_ptr<AudioStream>> AudioStream::create(std::shared_ptr<const Scene> scene,
                                                           const ProbeTarget& probe, int frame_ms) {
  auto s = std::unique_ptr<AudioStream>(new AudioStream());
  HVC_ASSIGN_OR_RETURN(s->sonifier_, ProbeSonifier::create(std::move(scene), probe, 48000));
  HVC_ASSIGN_OR_RETURN(s->encoder_, OpusPacketEncoder::create(1, frame_ms));
  s->pcm_.resize(static_cast<std::size_t>(s->encoder_->frame_samples()));
  return s;
}

StatusOr<AudioPacket> AudioStream::next(double scene_time) {
  HVC_ASSIGN_OR_RETURN(const ProbeSound sound, sonifier_->update(scene_time));
  sonifier_->render(pcm_.data(), static_cast<int>(pcm_.size()));
  AudioPacket p;
  HVC_RETURN_IF_ERROR(encoder_->encode(pcm_.data(), p.opus));
  p.first_sample = position_;
  p.samples = static_cast<int>(pcm_.size());
  p.scene_time = scene_time;
  p.length_bohr = sound.length_bohr;
  p.pitch_hz = sound.pitch_hz;
  position_ += pcm_.size();
  return p;
}

}  // namespace hvc
