// The server's configuration: where it listens, what it renders with, and its limits. Each
// field has a default that suits one workstation; the ones a deployment sets have command-line
// flags (server/main.cpp), the rest are for tests and benchmarks.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/backend/backend.h"

namespace hvc::server {

// The default bounds on one frame's trilinear samples (request_mapping.h's
// frame_sample_bound): about ten seconds of the CPU backend on two cores, and of an H100.
inline constexpr double kDefaultMaxFrameSamplesCpu = 8e9;
inline constexpr double kDefaultMaxFrameSamplesCuda = 1e12;

// A replica name: 1-32 of a-z, 0-9 and '-' (it begins session ids and names a proxy upstream).
inline Status check_replica_id(std::string_view name) {
  bool ok = !name.empty() && name.size() <= 32;
  for (char c : name) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-');
  if (ok) return ok_status();
  return invalid_argument("--replica-id must be 1-32 of a-z, 0-9 and '-', not " +
                          quote_input(name));
}

// Render workers per CUDA device where the configuration leaves it open: each renders on its own
// stream, so this many frames are in flight on a device at once.
constexpr int kCudaRenderWorkers = 8;

struct ServerConfig {
  std::string listen = "127.0.0.1:50051";
  std::string metrics_listen;  // HOST:PORT for Prometheus' /metrics (HTTP); empty: none
  // This replica's name behind a proxy (1-32 of a-z, 0-9, '-'): shared session ids start with
  // "NAME.", and clients send the id as `hvcast-session` metadata, which the proxy routes by.
  std::string replica_id;
  BackendKind backend = BackendKind::kAuto;
  // The CUDA devices rendered on: "all", or ordinals "0,2" (server/device_pool.h).
  std::string devices = "all";
  std::string scenes_dir;  // empty: built-in scenes only; scene files load from here alone
  int max_side = 3840;     // pixels per image side
  long long max_pixels = 3840LL * 2160;  // pixels per image
  int max_sessions = 256;                // live sessions, private and shared
  int max_viewers = 512;                 // streams joined to one shared session
  int unattached_session_ms = 10000;     // a shared session nobody joins ends after this
  int shared_idle_ms = 60000;            // one whose streams all left ends after this
  int max_unattached_per_client = 4;     // shared sessions of one client not joined yet
  // ... and of one host, for all the browsers a gateway there calls for (session.h's Creator)
  int max_unattached_per_host = 64;
  int max_message_bytes = 64 << 20;       // gRPC send/receive limit (frames need > 4 MiB)
  double max_updates_per_second = 2000;   // per stream; more is RESOURCE_EXHAUSTED
  std::size_t max_scene_bytes = 1 << 20;  // scene JSON sent by clients
  int max_sequence_frames = 10000;
  int keepalive_ms = 20000;  // pings idle clients; dead ones go within a minute
  int keepalive_timeout_ms = 10000;
  int refine_after_ms = 120;  // camera still this long: a FINAL frame follows
  int pipeline_depth = 3;     // frames of one session rendering or encoding at once
  int encode_threads = 0;     // 0: half the cores, at least 2
  int render_workers = 0;     // 0: kCudaRenderWorkers per CUDA device, 1 on the CPU
  int batch_workers = 1;      // render workers of the batch lane (RenderFrame, RenderSequence)
  // The most trilinear samples one frame may take by its bound (see above); 0: the backend's
  // default. A frame over it is refused with RESOURCE_EXHAUSTED.
  double max_frame_samples = 0;
  std::string api_token;  // non-empty: every call needs "authorization: Bearer TOKEN"
  // TLS: PEM files of the server's certificate chain and private key (both, or neither: plain
  // text). With a client CA as well, clients must present a certificate it signed.
  std::string tls_cert_file, tls_key_file, tls_client_ca_file;
  // What one scene's evaluator may cache, and what all scenes together may hold (their series
  // plus that cache bound each); past it, idle client scenes are unloaded, least recently used
  // first, else a load is refused.
  std::size_t max_resident_bytes_per_scene = std::size_t(1) << 30;
  std::size_t max_scene_bytes_total = std::size_t(8) << 30;
  int max_scenes_per_client = 8;  // scenes one client host may hold loaded
  // Uploads (server/upload_store.h), in memory: per identity, in all (with the scenes, also
  // within max_scene_bytes_total), files per identity, and when a file no scene uses goes.
  std::size_t max_upload_bytes_per_client = std::size_t(1) << 30;
  std::size_t max_upload_bytes = std::size_t(4) << 30;
  int max_upload_files_per_client = 1000;
  int upload_expiry_s = 3600;
  int scene_idle_unload_s = 3600;  // a client scene nobody used this long is unloaded
  bool pool_buffers = true;        // reuse frame buffers (off only to measure what the pool saves)
  bool planar_jpeg = true;  // 4:2:0 frames as YUV planes from the backend (off: RGB, to measure)
  // A frame's JPEG sent to every Interact stream from the encoded frame's own memory
  // (server/frame_bytes.h) instead of copied into each stream's message (off only to measure).
  bool share_frame_bytes = true;
};

}  // namespace hvc::server
