// hvcast-sonify: a probe's sound, offline, sweeping scene time.
#include <cmath>
#include <cstdio>
#include <string>

#include "core/audio/ogg_opus.h"
#include "core/audio/probe_sonifier.h"
#include "core/image/image_io.h"
#include "core/util/cli_args.h"
#include "core/util/log.h"
#include "core/util/tool_main.h"

namespace {

constexpr const char* kUsage =
    "usage: hvcast-sonify [--scene NAME|FILE] --probe ID|bond:A-B|ray:X,Y,Z:DX,DY,DZ\n"
    "                     [--from T0] [--to T1] --duration SECONDS [--rate HZ]\n"
    "                     --out FILE.opus|FILE.wav\n"
    "  Sweeps scene time from T0 to T1 (default 0 to 1) over the duration and renders the probe\n"
    "  as a plucked string. Opus output is Ogg Opus at 48 kHz; WAV is 16-bit PCM at --rate\n"
    "  (default: the scene's). Prints the measured length (bohr) and pitch at a few points.\n";

struct Options {
  std::string scene = "hcn-hnc", probe, out;
  double from = 0.0, to = 1.0, duration = -1.0;
  int rate = 0;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

hvc::Status parse(int argc, char** argv, Options& o) {
  hvc::ArgCursor args(argc, argv);
  while (!args.done()) {
    const std::string flag(args.flag());
    HVC_ASSIGN_OR_RETURN(const std::string_view v, args.value());
    if (flag == "--scene") {
      o.scene = v;
    } else if (flag == "--probe") {
      o.probe = v;
    } else if (flag == "--out") {
      o.out = v;
    } else if (flag == "--from") {
      HVC_ASSIGN_OR_RETURN(o.from, hvc::parse_number_arg(flag, v));
    } else if (flag == "--to") {
      HVC_ASSIGN_OR_RETURN(o.to, hvc::parse_number_arg(flag, v));
    } else if (flag == "--duration") {
      HVC_ASSIGN_OR_RETURN(o.duration, hvc::parse_number_arg(flag, v));
    } else if (flag == "--rate") {
      HVC_ASSIGN_OR_RETURN(const long long r, hvc::parse_integer_arg(flag, v, 8000, 192000));
      o.rate = static_cast<int>(r);
    } else {
      return hvc::invalid_argument("unknown option '" + flag + "'");
    }
  }
  if (o.probe.empty()) return hvc::invalid_argument("--probe is required");
  if (!(o.duration > 0.0 && o.duration <= 3600.0)) {
    return hvc::invalid_argument("--duration SECONDS is required, in (0, 3600]");
  }
  if (o.out.empty() || !(ends_with(o.out, ".opus") || ends_with(o.out, ".wav"))) {
    return hvc::invalid_argument("--out must name a .opus or .wav file");
  }
  if (ends_with(o.out, ".opus") && o.rate != 0 && o.rate != 48000) {
    return hvc::invalid_argument("--rate: Opus output is always 48000 Hz");
  }
  return hvc::ok_status();
}

int fail(const hvc::Status& s) {
  std::fprintf(stderr, "hvcast-sonify: %s\n", s.to_string().c_str());
  return 1;
}

int run(const Options& o) {
  auto loaded = hvc::load_scene(o.scene);
  if (!loaded.ok()) return fail(loaded.status());
  auto scene = std::make_shared<const hvc::Scene>(std::move(loaded).value());
  for (const auto& [flag, t] : {std::pair<const char*, double>{"--from", o.from}, {"--to", o.to}}) {
    const auto in_range = scene->series->bracket(t);
    if (!in_range.ok()) return fail(in_range.status().with_context(flag));
  }
  auto probe = hvc::find_or_parse_probe(*scene, o.probe);
  if (!probe.ok()) return fail(probe.status());
  const bool opus = ends_with(o.out, ".opus");
  const int rate = opus ? 48000 : (o.rate != 0 ? o.rate : scene->sound.sample_rate);
  const int chunk = rate / 50;  // 20 ms
  const long long total = std::llround(o.duration * rate);
  const long long chunks = (total + chunk - 1) / chunk;
  auto time_at = [&](long long sample) {
    const double w = std::min(1.0, double(sample) / double(std::max<long long>(total - 1, 1)));
    return o.from + (o.to - o.from) * w;
  };
  std::printf("%s: probe '%s' (%s), scene %s t %.3f -> %.3f over %.2f s at %d Hz\n", o.out.c_str(),
              probe->id.c_str(), probe->describe().c_str(), scene->name.c_str(), o.from, o.to,
              o.duration, rate);
  std::printf("  map: %.1f Hz at %.3f bohr, sensitivity %.1f: %.1f cents per 0.01 bohr\n",
              scene->sound.reference_pitch_hz, scene->sound.reference_length_bohr,
              scene->sound.sensitivity,
              hvc::cents_per_length(scene->sound, scene->sound.reference_length_bohr, -0.01));
  const long long report_every = std::max<long long>(chunks / 6, 1);
  auto report = [&](long long c, const hvc::ProbeSound& s) {
    if (c % report_every == 0 || c == chunks - 1) {
      std::printf("  t=%.4f  length %.4f bohr  pitch %.2f Hz%s\n", s.scene_time, s.length_bohr,
                  s.pitch_hz, s.plucked ? "  (plucked)" : "");
    }
  };
  hvc::Status written = hvc::ok_status();
  if (opus) {
    auto stream = hvc::AudioStream::create(scene, *probe);
    if (!stream.ok()) return fail(stream.status());
    hvc::OggOpusWriter ogg(1, (*stream)->pre_skip(), 48000);
    // The encoder delays its output by the pre-skip: encode that much more, which the final
    // granule then trims, so the file plays exactly the duration asked for.
    const long long packets = (total + (*stream)->pre_skip() + chunk - 1) / chunk;
    for (long long c = 0; c < packets; ++c) {
      auto packet = (*stream)->next(time_at(c * chunk));
      if (!packet.ok()) return fail(packet.status());
      if (c < chunks) report(c, {packet->scene_time, packet->length_bohr, packet->pitch_hz, false});
      const hvc::Status added =
          ogg.add_packet(packet->opus.data(), packet->opus.size(), packet->samples);
      if (!added.ok()) return fail(added);
    }
    const hvc::Status done = ogg.finish(total);
    if (!done.ok()) return fail(done);
    written = hvc::write_binary_file(o.out, ogg.bytes());
  } else {
    auto sonifier = hvc::ProbeSonifier::create(scene, *probe, rate);
    if (!sonifier.ok()) return fail(sonifier.status());
    std::vector<float> pcm(static_cast<std::size_t>(chunks * chunk));
    for (long long c = 0; c < chunks; ++c) {
      auto s = (*sonifier)->update(time_at(c * chunk));
      if (!s.ok()) return fail(s.status());
      report(c, *s);
      (*sonifier)->render(pcm.data() + c * chunk, chunk);
    }
    pcm.resize(static_cast<std::size_t>(total));
    written = hvc::write_binary_file(o.out, hvc::encode_wav(pcm, 1, rate));
  }
  if (!written.ok()) return fail(written);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  hvc::log::init("warn");
  Options o;
  return hvc::tool_main(
      "hvcast-sonify", kUsage, argc, argv, [&] { return parse(argc, argv, o); },
      [&] { return run(o); });
}
