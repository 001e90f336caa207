#include "server/malformed_request_status.h"

#include <google/protobuf/descriptor.h>

#include <string>

#include "hvcast/v1/service.grpc.pb.h"

namespace hvc::server {

namespace {

// "/hvcast.v1.HvcastService/RenderFrame" -> "hvcast.v1.FrameRequest"; empty for any other path.
std::string request_type_of(const char* path) {
  const std::string prefix =
      std::string("/") + hvcast::v1::HvcastService::service_full_name() + "/";
  const std::string p = path == nullptr ? "" : path;
  if (p.rfind(prefix, 0) != 0) return "";
  const auto* service = google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(
      hvcast::v1::HvcastService::service_full_name());
  const auto* method =
      service == nullptr ? nullptr : service->FindMethodByName(p.substr(prefix.size()));
  return method == nullptr ? "" : method->input_type()->full_name();
}

class MalformedRequestStatus : public grpc::experimental::Interceptor {
 public:
  explicit MalformedRequestStatus(std::string request_type)
      : request_type_(std::move(request_type)) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    using grpc::experimental::InterceptionHookPoints;
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status s = methods->GetSendStatus();
      if (s.error_code() == grpc::StatusCode::UNIMPLEMENTED && s.error_message().empty()) {
        methods->ModifySendStatus(
            grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                         "malformed message: the request's bytes are not a " + request_type_));
      }
    }
    methods->Proceed();
  }

 private:
  std::string request_type_;
};

class MalformedRequestStatusFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    if (info->type() == grpc::experimental::ServerRpcInfo::Type::BIDI_STREAMING) return nullptr;
    std::string type = request_type_of(info->method());
    return type.empty() ? nullptr : new MalformedRequestStatus(std::move(type));
  }
};

}  // namespace

std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>>
malformed_request_interceptors() {
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> out;
  out.push_back(std::make_unique<MalformedRequestStatusFactory>());
  return out;
}

}  // namespace hvc::server
