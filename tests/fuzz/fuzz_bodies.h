// The fuzz targets' bodies: each takes arbitrary bytes and must neither crash nor trip a
// sanitizer, whatever they are. The libFuzzer programs (fuzz_*_main.cpp, built by
// scripts/fuzz.sh with clang's fuzzer and sanitizers) call them, and so does the ordinary test
// suite (replay_test.cpp), which replays the seed corpora and every input a fuzzer ever found,
// so a crash once found stays fixed.
#pragma once

#include <cstddef>
#include <cstdint>

namespace hvc::fuzz {

// A cube file's text (psi4, NWChem, Gaussian's layout) through the cube reader.
void cube_reader(const std::uint8_t* data, std::size_t size);
// Scene JSON through the JSON mapping and the scene compiler, on the built-in series.
void scene_json(const std::uint8_t* data, std::size_t size);
// A request as the server receives it: the first byte picks the RPC (FrameRequest,
// SequenceRequest, CreateSessionRequest, ClientUpdate, LoadSceneRequest, UnloadSceneRequest),
// the rest is its protobuf bytes, checked by the server's request validation against the
// built-in scene (and a session's update path for ClientUpdate).
void request(const std::uint8_t* data, std::size_t size);

// What a browser sends the gateway: the first byte picks a WebSocket text message (a tab update's
// JSON through the gateway's decoding and its checks: metadata values, the tab's cost bound), an
// HTTP request (Beast's parser, then the gateway's Host and Origin checks, the scene name's
// percent-decoding and the page lookup), or a Host header's value alone.
void gateway(const std::uint8_t* data, std::size_t size);

// A wavefunction file's text: the first byte picks the Molden reader, the FCHK reader or the XYZ
// trajectory reader; a wavefunction read is then prepared for evaluation and its density and
// ESP evaluated at one point (the normalisation check included).
void wavefunction(const std::uint8_t* data, std::size_t size);

// Loads what the bodies share (the built-in scene, aligned and resampled: seconds under the
// sanitizers) before libFuzzer starts timing inputs.
void prepare();

}  // namespace hvc::fuzz
