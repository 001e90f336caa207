// gRPC's callback API answers a unary or server-streaming call whose request bytes do not parse
// with UNIMPLEMENTED and no message, before any hvcast code runs (its typed handler fails the call
// so). For a method the service has, that can only mean a malformed request: this interceptor
// rewrites that status to INVALID_ARGUMENT naming the message type the bytes should have been.
// (Interact reads raw bytes and says so itself.)
#pragma once

#include <grpcpp/support/server_interceptor.h>

#include <memory>
#include <vector>

namespace hvc::server {

// The factories to give ServerBuilder::experimental().SetInterceptorCreators().
std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>>
malformed_request_interceptors();

}  // namespace hvc::server
