// hvcast-bench audio: the auditory renderer's costs on this machine's CPU (audio runs on the
// CPU on every backend: 48 kHz of one string is far below what a GPU launch would pay off).
//  - synthesis alone and synthesis plus Opus encoding, in CPU seconds per second of audio, for
//    each fractional-delay method;
//  - the probe's ray cast per update;
//  - the delay from a probe change to the first packet that carries it, and to the pitch
//    settling (the glide).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>

#include "core/audio/probe_sonifier.h"
#include "core/tools/bench_util.h"

namespace hvc::bench {
namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

const char* method_name(FractionalDelayMethod m) {
  switch (m) {
    case FractionalDelayMethod::kLinear:
      return "linear";
    case FractionalDelayMethod::kLagrange3:
      return "lagrange3";
    case FractionalDelayMethod::kAllpass:
      return "allpass";
  }
  return "?";
}

}  // namespace

int bench_audio(int /*argc*/, char** /*argv*/) {
  auto loaded = load_builtin_scene("hcn-hnc");
  exit_on_error(loaded.status(), "scene");
  auto scene = std::make_shared<const Scene>(std::move(loaded).value());
  const ProbeTarget probe = *scene->find_probe("nc-bond");
  const double seconds = 20.0;
  std::printf("== audio, built-in scene hcn-hnc, probe nc-bond, %.0f s of 48 kHz mono per run\n",
              seconds);
  for (auto m : {FractionalDelayMethod::kLinear, FractionalDelayMethod::kLagrange3,
                 FractionalDelayMethod::kAllpass}) {
    SoundParams p = scene->sound;
    p.method = m;
    StringVoice voice(p);
    voice.set_pitch(220);
    voice.pluck();
    std::vector<float> pcm(960);
    const double c0 = cpu_seconds();
    for (int i = 0; i < int(seconds * 50); ++i) {
      voice.set_pitch(180.0 + 60.0 * std::sin(i * 0.01));
      voice.render(pcm.data(), 960);
    }
    const double synth = (cpu_seconds() - c0) / seconds;
    std::printf("synthesis, %-10s %10.6f CPU s per s of audio (%.0fx real time)\n", method_name(m),
                synth, 1.0 / synth);
  }
  auto stream = AudioStream::create(scene, probe);
  exit_on_error(stream.status(), "audio stream");
  std::vector<double> next_ms;
  const double c0 = cpu_seconds();
  const int packets = int(seconds * 50);
  for (int i = 0; i < packets; ++i) {
    const double w0 = now_ms();
    auto packet = (*stream)->next(double(i) / (packets - 1));
    exit_on_error(packet.status(), "packet");
    next_ms.push_back(now_ms() - w0);
  }
  const double total = (cpu_seconds() - c0) / seconds;
  std::printf("probe + synthesis + Opus    %10.6f CPU s per s of audio (%.0fx real time)\n", total,
              1.0 / total);
  // The probe's ray cast alone.
  std::vector<double> cast_us;
  for (int i = 0; i < 2000; ++i) {
    auto atoms = scene->series->atoms_at((i % 100) / 99.0);
    const double w0 = now_ms();
    auto m = measure_probe(probe, *atoms, scene->atom_radius_scale);
    cast_us.push_back((now_ms() - w0) * 1e3);
    exit_on_error(m.status(), "probe");
  }
  const Timing cast = summarise(cast_us);
  std::printf("probe ray cast per update   %10.3f us (%.3f..%.3f)\n", cast.median, cast.min,
              cast.max);
  const Timing next = summarise(next_ms);
  const double packet_ms = 1000.0 * (*stream)->frame_samples() / 48000.0;
  std::printf("one packet (measure, synthesise, encode) %.3f ms (%.3f..%.3f)\n", next.median,
              next.min, next.max);
  std::printf(
      "probe change -> first packet carrying it: the next packet, ready %.3f ms after the\n"
      "  update and holding %.0f ms of audio; the pitch covers 63%% of a change in %.0f ms (glide)"
      "\n  and the Opus encoder adds its lookahead of %.1f ms\n",
      next.median, packet_ms, scene->sound.glide_ms, (*stream)->pre_skip() / 48.0);
  return 0;
}

}  // namespace hvc::bench
