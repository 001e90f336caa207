// The one place hvc::Status becomes grpc::Status (design: errors map to gRPC codes in server/
// alone).
#pragma once

#include <grpcpp/support/status.h>

#include "core/util/status.h"

namespace hvc::server {

// The most of a message that goes back: a safety net under quote_input() (core/util/status.h), so
// no message can overflow gRPC's metadata and turn into another error.
inline constexpr std::size_t kMaxStatusMessageBytes = 2048;

inline std::string bounded_message(const std::string& m) {
  if (m.size() <= kMaxStatusMessageBytes) return m;
  return m.substr(0, kMaxStatusMessageBytes) + "... (" + std::to_string(m.size()) + " bytes)";
}

inline grpc::Status to_grpc(const Status& status) {
  const Status s(status.code(), bounded_message(status.message()));
  switch (s.code()) {
    case StatusCode::kOk:
      return grpc::Status::OK;
    case StatusCode::kInvalidArgument:
      return {grpc::StatusCode::INVALID_ARGUMENT, s.message()};
    case StatusCode::kNotFound:
      return {grpc::StatusCode::NOT_FOUND, s.message()};
    case StatusCode::kOutOfRange:
      // A time outside the scene's range is a bad request field, not an iteration past the end.
      return {grpc::StatusCode::INVALID_ARGUMENT, s.message()};
    case StatusCode::kFailedPrecondition:
      return {grpc::StatusCode::FAILED_PRECONDITION, s.message()};
    case StatusCode::kResourceExhausted:
      return {grpc::StatusCode::RESOURCE_EXHAUSTED, s.message()};
    case StatusCode::kDataLoss:
      return {grpc::StatusCode::DATA_LOSS, s.message()};
    case StatusCode::kUnavailable:
      return {grpc::StatusCode::UNAVAILABLE, s.message()};
    case StatusCode::kInternal:
      return {grpc::StatusCode::INTERNAL, s.message()};
    case StatusCode::kPermissionDenied:
      return {grpc::StatusCode::PERMISSION_DENIED, s.message()};
  }
  return {grpc::StatusCode::UNKNOWN, s.message()};
}

}  // namespace hvc::server
