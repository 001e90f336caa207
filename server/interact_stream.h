// Interact: one bidirectional stream of a private or shared session. The client's updates are
// read raw and parsed here, so bytes that are not a ClientUpdate end the stream with
// INVALID_ARGUMENT (a generated reader would report them as a clean end); everything the
// session offers goes out through one StreamOutbox.
#pragma once

#include <grpcpp/grpcpp.h>

namespace hvc::server {

class HvcastServiceImpl;

// The reactor for one Interact call (refusing it at once where `ctx` is not authorised).
grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* start_interact(
    HvcastServiceImpl& service, grpc::CallbackServerContext* ctx);

}  // namespace hvc::server
