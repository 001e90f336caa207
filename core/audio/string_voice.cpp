#include "core/audio/string_voice.h"

#include <algorithm>
#include <cmath>

namespace hvc {
namespace {

bool in_range(double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; }

Status sound_error(const std::string& field, const std::string& what) {
  return invalid_argument("sound." + field + ": " + what);
}

int capacity_for(double min_hz, int rate) {
  const double most = 0.5 * (rate / min_hz) + 8.0;
  int c = 64;
  while (c < most) c *= 2;
  return c;
}

}  // namespace

StatusOr<SoundParams> sound_params(const hvcast::v1::Sound& s) {
  SoundParams p;
  if (s.reference_length_bohr() != 0) {
    if (!in_range(s.reference_length_bohr(), 0, 100)) {
      return sound_error("reference_length_bohr", "must be in (0, 100]");
    }
    p.reference_length_bohr = s.reference_length_bohr();
  }
  if (s.reference_pitch_hz() != 0) {
    if (!(s.reference_pitch_hz() >= 20 && s.reference_pitch_hz() <= 4000)) {
      return sound_error("reference_pitch_hz", "must be in [20, 4000]");
    }
    p.reference_pitch_hz = s.reference_pitch_hz();
  }
  if (s.sensitivity() != 0) {
    if (!in_range(s.sensitivity(), 0, 50)) return sound_error("sensitivity", "must be in (0, 50]");
    p.sensitivity = s.sensitivity();
  }
  if (s.decay_seconds() != 0) {
    if (!in_range(s.decay_seconds(), 0, 60)) {
      return sound_error("decay_seconds", "must be in (0, 60]");
    }
    p.decay_seconds = s.decay_seconds();
  }
  if (s.repluck() != hvcast::v1::Sound::REPLUCK_UNSPECIFIED) p.repluck = s.repluck();
  if (s.repluck_change_bohr() != 0) {
    if (!in_range(s.repluck_change_bohr(), 0, 10)) {
      return sound_error("repluck_change_bohr", "must be in (0, 10]");
    }
    p.repluck_change_bohr = s.repluck_change_bohr();
  }
  if (s.sample_rate_hz() != 0) {
    if (s.sample_rate_hz() != 44100 && s.sample_rate_hz() != 48000 && s.sample_rate_hz() != 96000) {
      return sound_error("sample_rate_hz", "must be 44100, 48000 or 96000");
    }
    p.sample_rate = s.sample_rate_hz();
  }
  if (s.pluck_position() != 0) {
    if (!in_range(s.pluck_position(), 0, 0.5)) {
      return sound_error("pluck_position", "must be in (0, 0.5]");
    }
    p.pluck_position = s.pluck_position();
  }
  switch (s.fractional_delay()) {
    case hvcast::v1::Sound::ALLPASS:
      p.method = FractionalDelayMethod::kAllpass;
      break;
    case hvcast::v1::Sound::LINEAR:
      p.method = FractionalDelayMethod::kLinear;
      break;
    default:
      p.method = FractionalDelayMethod::kLagrange3;
      break;
  }
  if (s.glide_ms() != 0) {
    if (!(s.glide_ms() >= 0 && s.glide_ms() <= 1000)) {
      return sound_error("glide_ms", "must be in [0, 1000]");
    }
    p.glide_ms = s.glide_ms();
  }
  if (s.min_pitch_hz() != 0) p.min_pitch_hz = s.min_pitch_hz();
  if (s.max_pitch_hz() != 0) p.max_pitch_hz = s.max_pitch_hz();
  // The string needs at least kMinFractionalDelay samples per rail: f0 <= R / 4.5.
  const double highest = p.sample_rate / (2.0 * kMinFractionalDelay + 0.5);
  if (!(p.min_pitch_hz >= 20 && p.min_pitch_hz < p.max_pitch_hz && p.max_pitch_hz <= highest)) {
    return sound_error("min_pitch_hz", "the range must satisfy 20 <= min < max <= " +
                                           std::to_string(highest) + " Hz at this sample rate");
  }
  return p;
}

StatusOr<double> pitch_for_length(const SoundParams& p, double length_bohr) {
  if (!(length_bohr > 0.0) || !std::isfinite(length_bohr)) {
    return invalid_argument("probe length must be a positive, finite distance (bohr)");
  }
  const double f =
      p.reference_pitch_hz * std::pow(p.reference_length_bohr / length_bohr, p.sensitivity);
  return std::clamp(f, p.min_pitch_hz, p.max_pitch_hz);
}

double cents_per_length(const SoundParams& p, double length_bohr, double delta_bohr) {
  return 1200.0 * p.sensitivity * std::log2((length_bohr + delta_bohr) / length_bohr);
}

StringVoice::StringVoice(const SoundParams& params) : params_(params) {
  const int cap = capacity_for(params.min_pitch_hz, params.sample_rate);
  right_.assign(static_cast<std::size_t>(cap), 0.0f);
  left_.assign(static_cast<std::size_t>(cap), 0.0f);
  string_.right.data = right_.data();
  string_.left.data = left_.data();
  string_.right.mask = string_.left.mask = cap - 1;
  string_.method = params.method;
  const double tau = params.glide_ms * 1e-3 * params.sample_rate;
  smoothing_ = tau > 0 ? static_cast<float>(1.0 - std::exp(-1.0 / tau)) : 1.0f;
  // At rest on the reference pitch until the first set_pitch, which jumps there (no glide).
  target_hz_ = params.reference_pitch_hz;
  target_delay_ = rail_delay_for(static_cast<float>(target_hz_), float(params.sample_rate));
  string_.rail_delay = target_delay_;
  update_gain();
}

void StringVoice::set_pitch(double hz) {
  target_hz_ = std::clamp(std::isfinite(hz) ? hz : params_.reference_pitch_hz, params_.min_pitch_hz,
                          params_.max_pitch_hz);
  target_delay_ = rail_delay_for(static_cast<float>(target_hz_), float(params_.sample_rate));
  if (!started_) {
    string_.rail_delay = target_delay_;
    started_ = true;
  }
  update_gain();
}

void StringVoice::update_gain() {
  // 60 dB in decay_seconds: g^(loops) = 1e-3 with loops = T60 * R / loop_length.
  const double loop = 2.0 * target_delay_ + 0.5;
  const double g = std::pow(10.0, -3.0 * loop / (params_.decay_seconds * params_.sample_rate));
  set_loop_gain(string_, static_cast<float>(g));
}

void StringVoice::pluck() {
  hvc::pluck(string_, params_.amplitude, static_cast<float>(params_.pluck_position));
}

void StringVoice::render(float* out, int n) {
  for (int i = 0; i < n; ++i) {
    string_.rail_delay += smoothing_ * (target_delay_ - string_.rail_delay);
    out[i] = string_step(string_);
  }
}

double StringVoice::current_pitch() const {
  return fundamental_for(string_.rail_delay, float(params_.sample_rate));
}

}  // namespace hvc
