// The plucked-string voice a probe drives: the waveguide of kernels/audio/plucked_string.h with
// its storage, the map from probe length to pitch, and glides. The rail delay follows its target
// through a one-pole smoother (time constant glide_ms) per sample, so a length that changes, or
// jumps, between chunks bends the pitch without clicks or zipper noise. Deterministic: the same
// calls give the same samples.
#pragma once

#include <vector>

#include "core/util/status.h"
#include "hvcast/v1/scene.pb.h"
#include "kernels/audio/plucked_string.h"

namespace hvc {

struct SoundParams {
  double reference_length_bohr = 2.2;
  double reference_pitch_hz = 220.0;
  double sensitivity = 12.0;
  double decay_seconds = 1.5;
  hvcast::v1::Sound::Repluck repluck = hvcast::v1::Sound::ON_FRAME;
  double repluck_change_bohr = 0.005;
  int sample_rate = 48000;
  double pluck_position = 0.2;
  FractionalDelayMethod method = FractionalDelayMethod::kLagrange3;
  double glide_ms = 20.0;
  double min_pitch_hz = 40.0, max_pitch_hz = 4000.0;
  float amplitude = 0.5f;
};

// The scene's sound message with defaults for zeros, range-checked (errors name the field).
StatusOr<SoundParams> sound_params(const hvcast::v1::Sound& spec);

// f = f_ref (L_ref / L)^k, clamped to [min, max] Hz. A non-positive or non-finite length is an
// error, never a NaN pitch.
StatusOr<double> pitch_for_length(const SoundParams& p, double length_bohr);
// Cents of pitch per `delta` bohr of length at `length_bohr` (the map's sensitivity, stated).
double cents_per_length(const SoundParams& p, double length_bohr, double delta_bohr);

class StringVoice {
 public:
  explicit StringVoice(const SoundParams& params);

  // Sets the pitch to glide to (Hz, clamped to the voice's range). The first call jumps.
  void set_pitch(double hz);
  void pluck();
  // Renders n samples into out (mono, [-1, 1] nominally).
  void render(float* out, int n);

  double target_pitch() const { return target_hz_; }
  double current_pitch() const;
  double loop_gain() const { return string_.loop_gain; }
  const SoundParams& params() const { return params_; }

 private:
  void update_gain();

  SoundParams params_;
  std::vector<float> right_, left_;
  PluckedString string_;
  double target_hz_ = 0.0;
  float target_delay_ = 0.0f;
  float smoothing_ = 1.0f;  // one-pole coefficient per sample
  bool started_ = false;
};

}  // namespace hvc
