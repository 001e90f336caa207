// The probe's voice: the length-to-pitch map (monotonic, stated sensitivity), glides without
// clicks, jumps without NaN, every sample rate, and Opus round trips that keep the pitch.
#include "core/audio/string_voice.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/audio/ogg_opus.h"
#include "core/audio/opus_codec.h"
#include "core/audio/pitch_estimate.h"

namespace hvc {
namespace {

TEST(PitchMap, ShorterProbeSoundsHigherAndStatesItsCentsPerHundredthBohr) {
  SoundParams p;
  double previous = 1e9;
  for (double l = 2.0; l <= 2.4; l += 0.01) {
    const double f = *pitch_for_length(p, l);
    EXPECT_LT(f, previous);
    previous = f;
  }
  EXPECT_NEAR(*pitch_for_length(p, p.reference_length_bohr), p.reference_pitch_hz, 1e-9);
  EXPECT_NEAR(cents_per_length(p, 2.2, -0.01), -94.6, 0.1);
}

TEST(PitchMap, RefusesLengthsThatAreNotPositiveAndFinite) {
  SoundParams p;
  for (double l : {0.0, -1.0, std::nan(""), double(INFINITY)}) {
    EXPECT_FALSE(pitch_for_length(p, l).ok());
  }
}

TEST(SoundParams, OutOfRangeFieldsAreRefusedByName) {
  hvcast::v1::Sound s;
  s.set_sample_rate_hz(22050);
  EXPECT_NE(sound_params(s).status().message().find("sample_rate_hz"), std::string::npos);
  s = {};
  s.set_decay_seconds(-1);
  EXPECT_NE(sound_params(s).status().message().find("decay_seconds"), std::string::npos);
  s = {};
  s.set_max_pitch_hz(20000);  // beyond what a 2-sample rail can play at 48 kHz
  EXPECT_NE(sound_params(s).status().message().find("min_pitch_hz"), std::string::npos);
  s = {};
  s.set_pluck_position(0.7);
  EXPECT_NE(sound_params(s).status().message().find("pluck_position"), std::string::npos);
}

std::vector<float> render(StringVoice& v, int n) {
  std::vector<float> y(static_cast<std::size_t>(n));
  v.render(y.data(), n);
  return y;
}

double max_step(const std::vector<float>& y, std::size_t begin = 1) {
  double m = 0;
  for (std::size_t i = begin; i < y.size(); ++i)
    m = std::max(m, double(std::fabs(y[i] - y[i - 1])));
  return m;
}

TEST(StringVoice, GlidesWithoutClicks) {
  // Bound: the steepest sample-to-sample step of the steady string at the glide's top pitch;
  // a click or a zipper step would exceed it.
  SoundParams p;
  p.decay_seconds = 10;
  StringVoice steady(p);
  steady.set_pitch(440);
  steady.pluck();
  const double bound = max_step(render(steady, 48000));
  StringVoice v(p);
  v.set_pitch(220);
  v.pluck();
  std::vector<float> all;
  for (int chunk = 0; chunk < 50; ++chunk) {  // one second: 220 -> 440 Hz in 20 ms steps
    v.set_pitch(220.0 * std::pow(2.0, chunk / 50.0));
    const auto y = render(v, 960);
    all.insert(all.end(), y.begin(), y.end());
  }
  EXPECT_LT(max_step(all), 1.05 * bound);
  EXPECT_NEAR(v.current_pitch(), 220.0 * std::pow(2.0, 49 / 50.0), 5.0);
}

TEST(StringVoice, LengthThatJumpsBetweenChunksStaysFiniteAndBounded) {
  SoundParams p;
  StringVoice v(p);
  v.set_pitch(100);
  v.pluck();
  for (int chunk = 0; chunk < 200; ++chunk) {
    v.set_pitch(chunk % 2 == 0 ? 3000.0 : 60.0);
    if (chunk % 17 == 0) v.pluck();
    for (float s : render(v, 960)) {
      ASSERT_TRUE(std::isfinite(s));
      ASSERT_LE(std::fabs(s), 4.0f);
    }
  }
}

TEST(StringVoice, PitchIsRightAt44100And48000And96000Hz) {
  for (int rate : {44100, 48000, 96000}) {
    SoundParams p;
    p.sample_rate = rate;
    p.decay_seconds = 10;
    StringVoice v(p);
    v.set_pitch(329.63);
    v.pluck();
    const auto y = render(v, rate);
    EXPECT_LT(std::fabs(cents(estimate_f0(y, rate, 329.63, rate / 10), 329.63)), 1.0) << rate;
  }
}

TEST(StringVoice, SilenceInGivesSilenceOutAndAVeryLongSustainDoesNotDrift) {
  SoundParams p;
  p.decay_seconds = 60;
  StringVoice quiet(p);
  for (float s : render(quiet, 48000)) ASSERT_EQ(s, 0.0f);
  StringVoice v(p);
  v.set_pitch(440);
  v.pluck();
  const auto y = render(v, 48000 * 30);
  const double early = estimate_f0(y, 48000, 440, 4800);
  const double late = estimate_f0(y, 48000, 440, y.size() - 48000);
  // Within a cent of the target after 30 s as at the start (the estimate moves by a fraction of a
  // cent as the upper partials die away and the waveform turns sinusoidal).
  EXPECT_LT(std::fabs(cents(early, 440)), 1.0);
  EXPECT_LT(std::fabs(cents(late, 440)), 1.0);
}

TEST(OpusRoundTrip, DecodedOggOpusKeepsLengthPreSkipAndPitch) {
  SoundParams p;
  p.decay_seconds = 10;
  StringVoice v(p);
  v.set_pitch(523.25);
  v.pluck();
  auto enc = OpusPacketEncoder::create(1, 20, 96000);
  ASSERT_TRUE(enc.ok());
  const int frame = (*enc)->frame_samples();
  const std::int64_t wanted = 48000 + 123;  // not a whole number of packets
  OggOpusWriter ogg(1, (*enc)->lookahead(), 48000);
  std::vector<float> pcm(static_cast<std::size_t>(frame));
  std::vector<std::uint8_t> packet;
  for (std::int64_t done = 0; done < wanted + (*enc)->lookahead(); done += frame) {
    v.render(pcm.data(), frame);
    ASSERT_TRUE((*enc)->encode(pcm.data(), packet).ok());
    ASSERT_TRUE(ogg.add_packet(packet.data(), packet.size(), frame).ok());
  }
  ASSERT_TRUE(ogg.finish(wanted).ok());
  auto stream = read_ogg_opus(ogg.bytes());
  ASSERT_TRUE(stream.ok());
  EXPECT_EQ(stream->version, 1);
  EXPECT_EQ(stream->channels, 1);
  EXPECT_EQ(stream->pre_skip, (*enc)->lookahead());
  EXPECT_TRUE(stream->saw_end_of_stream);
  EXPECT_EQ(stream->final_granule, (*enc)->lookahead() + wanted);
  auto decoded = decode_ogg_opus(ogg.bytes());
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(static_cast<std::int64_t>(decoded->size()), wanted);
  EXPECT_LT(std::fabs(cents(estimate_f0(*decoded, 48000, 523.25, 4800), 523.25)), 1.0);
}

TEST(OpusRoundTrip, BrokenOggIsRefused) {
  EXPECT_FALSE(read_ogg_opus({'O', 'g', 'g', 'S', 0, 1, 2}).ok());
  OggOpusWriter ogg(1, 312, 48000);
  ASSERT_TRUE(ogg.finish().ok());
  auto bytes = ogg.bytes();
  bytes[40] ^= 0xff;  // inside the OpusHead page: its checksum no longer matches
  EXPECT_FALSE(read_ogg_opus(bytes).ok());
}

}  // namespace
}  // namespace hvc
