#include "server/reflection_v1.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <set>

namespace hvc::server {
namespace {

namespace v1 = grpc::reflection::v1;
namespace pb = google::protobuf;

void not_found(v1::ServerReflectionResponse& r, const std::string& what) {
  auto* e = r.mutable_error_response();
  e->set_error_code(static_cast<int>(grpc::StatusCode::NOT_FOUND));
  e->set_error_message(what);
}

// The file and every file it depends on, each once, as serialized FileDescriptorProtos.
void add_file_with_dependencies(const pb::FileDescriptor* file, std::set<std::string>& seen,
                                v1::FileDescriptorResponse* out) {
  if (file == nullptr || !seen.insert(file->name()).second) return;
  pb::FileDescriptorProto proto;
  file->CopyTo(&proto);
  out->add_file_descriptor_proto(proto.SerializeAsString());
  for (int i = 0; i < file->dependency_count(); ++i) {
    add_file_with_dependencies(file->dependency(i), seen, out);
  }
}

// Reads a request, writes its answer, reads the next: one write in flight, as gRPC requires.
class Reactor final
    : public grpc::ServerBidiReactor<v1::ServerReflectionRequest, v1::ServerReflectionResponse> {
 public:
  explicit Reactor(const ReflectionV1& service) : service_(service) { StartRead(&request_); }
  void OnReadDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status::OK);
      return;
    }
    response_ = service_.answer(request_);
    StartWrite(&response_);
  }
  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      return;
    }
    StartRead(&request_);
  }
  void OnDone() override { delete this; }

 private:
  const ReflectionV1& service_;
  v1::ServerReflectionRequest request_;
  v1::ServerReflectionResponse response_;
};

}  // namespace

grpc::ServerBidiReactor<v1::ServerReflectionRequest, v1::ServerReflectionResponse>*
ReflectionV1::ServerReflectionInfo(grpc::CallbackServerContext*) {
  return new Reactor(*this);
}

v1::ServerReflectionResponse ReflectionV1::answer(const v1::ServerReflectionRequest& q) const {
  const pb::DescriptorPool* pool = pb::DescriptorPool::generated_pool();
  v1::ServerReflectionResponse r;
  r.set_valid_host(q.host());
  *r.mutable_original_request() = q;
  std::set<std::string> seen;
  switch (q.message_request_case()) {
    case v1::ServerReflectionRequest::kListServices:
      for (const std::string& name : services_) {
        r.mutable_list_services_response()->add_service()->set_name(name);
      }
      break;
    case v1::ServerReflectionRequest::kFileByFilename: {
      const pb::FileDescriptor* file = pool->FindFileByName(q.file_by_filename());
      if (file == nullptr) {
        not_found(r, "no file " + q.file_by_filename().substr(0, 200));
      } else {
        add_file_with_dependencies(file, seen, r.mutable_file_descriptor_response());
      }
      break;
    }
    case v1::ServerReflectionRequest::kFileContainingSymbol: {
      const pb::FileDescriptor* file = pool->FindFileContainingSymbol(q.file_containing_symbol());
      if (file == nullptr) {
        not_found(r, "no symbol " + q.file_containing_symbol().substr(0, 200));
      } else {
        add_file_with_dependencies(file, seen, r.mutable_file_descriptor_response());
      }
      break;
    }
    case v1::ServerReflectionRequest::kFileContainingExtension: {
      const auto& e = q.file_containing_extension();
      const pb::Descriptor* type = pool->FindMessageTypeByName(e.containing_type());
      const pb::FieldDescriptor* field =
          type != nullptr ? pool->FindExtensionByNumber(type, e.extension_number()) : nullptr;
      if (field == nullptr) {
        not_found(r, "no extension " + std::to_string(e.extension_number()) + " of " +
                         e.containing_type().substr(0, 200));
      } else {
        add_file_with_dependencies(field->file(), seen, r.mutable_file_descriptor_response());
      }
      break;
    }
    case v1::ServerReflectionRequest::kAllExtensionNumbersOfType: {
      const pb::Descriptor* type = pool->FindMessageTypeByName(q.all_extension_numbers_of_type());
      if (type == nullptr) {
        not_found(r, "no message type " + q.all_extension_numbers_of_type().substr(0, 200));
        break;
      }
      std::vector<const pb::FieldDescriptor*> extensions;
      pool->FindAllExtensions(type, &extensions);
      auto* out = r.mutable_all_extension_numbers_response();
      out->set_base_type_name(type->full_name());
      for (const auto* f : extensions) out->add_extension_number(f->number());
      break;
    }
    default: {
      auto* e = r.mutable_error_response();
      e->set_error_code(static_cast<int>(grpc::StatusCode::UNIMPLEMENTED));
      e->set_error_message("an empty or unknown reflection request");
      break;
    }
  }
  return r;
}

}  // namespace hvc::server
