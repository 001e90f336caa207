// TLS with certificates the test makes (openssl's command line): the server speaks TLS, plain
// text clients get nowhere, and with a client CA only clients holding a certificate it signed
// get in; hvcast-client does the same from its flags.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "server/server_support.h"
#include "test_support.h"
#include "tool_runner.h"

namespace hvc {
namespace {

using testing::TempDir;
using testing::TestServer;
namespace v1 = hvcast::v1;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A CA, a server certificate for localhost and 127.0.0.1, and a client certificate, as PEM
// files in one folder.
class TestCertificates {
 public:
  TestCertificates() {
    const std::string d = dir_.file("");
    const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    dir_.write("server.ext", "subjectAltName=DNS:localhost,IP:127.0.0.1\n");
    dir_.write("client.ext", "extendedKeyUsage=clientAuth\n");
    const std::string script =
        "cd " + d + " && " + "openssl req -x509 " + key +
        " -keyout ca.key -out ca.pem -days 2 -subj /CN=hvcast-test-ca && " + "openssl req " + key +
        " -keyout server.key -out server.csr -subj /CN=localhost && " +
        "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
        "-out server.pem -days 2 -extfile server.ext && " +
        "openssl req " + key + " -keyout client.key -out client.csr -subj /CN=hvcast-client && " +
        "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial "
        "-out client.pem -days 2 -extfile client.ext";
    made_ = std::system(("(" + script + ") >/dev/null 2>&1").c_str()) == 0;
  }
  bool made() const { return made_; }
  std::string path(const std::string& name) const { return dir_.file(name); }

 private:
  TempDir dir_;
  bool made_ = false;
};

grpc::Status list(TestServer& server, std::shared_ptr<grpc::ChannelCredentials> credentials) {
  auto stub = v1::HvcastService::NewStub(server.channel(std::move(credentials)));
  grpc::ClientContext ctx;
  testing::set_deadline(ctx, 5);
  v1::ListScenesResponse scenes;
  return stub->ListScenes(&ctx, {}, &scenes);
}

grpc::SslCredentialsOptions trusting(const TestCertificates& certs, bool with_client_cert) {
  grpc::SslCredentialsOptions o;
  o.pem_root_certs = read(certs.path("ca.pem"));
  if (with_client_cert) {
    o.pem_cert_chain = read(certs.path("client.pem"));
    o.pem_private_key = read(certs.path("client.key"));
  }
  return o;
}

TEST(Tls, TheServerSpeaksTlsAndPlainTextClientsGetNowhere) {
  TestCertificates certs;
  ASSERT_TRUE(certs.made()) << "openssl could not make the test certificates";
  server::ServerConfig config;
  config.tls_cert_file = certs.path("server.pem");
  config.tls_key_file = certs.path("server.key");
  TestServer server(config);
  EXPECT_TRUE(list(server, grpc::SslCredentials(trusting(certs, false))).ok());
  EXPECT_EQ(list(server, grpc::InsecureChannelCredentials()).error_code(),
            grpc::StatusCode::UNAVAILABLE);
  // The real client, as a user runs it.
  const auto run =
      testing::run_tool("hvcast-client", "--server " + server.address() + " --tls-ca " +
                                             certs.path("ca.pem") + " list");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("hcn-hnc"), std::string::npos) << run.out;
}

TEST(Tls, WithAClientCaOnlyClientsWithACertificateItSignedGetIn) {
  TestCertificates certs;
  ASSERT_TRUE(certs.made()) << "openssl could not make the test certificates";
  server::ServerConfig config;
  config.tls_cert_file = certs.path("server.pem");
  config.tls_key_file = certs.path("server.key");
  config.tls_client_ca_file = certs.path("ca.pem");
  TestServer server(config);
  EXPECT_TRUE(list(server, grpc::SslCredentials(trusting(certs, true))).ok());
  EXPECT_FALSE(list(server, grpc::SslCredentials(trusting(certs, false))).ok());
  const auto run = testing::run_tool(
      "hvcast-client", "--server " + server.address() + " --tls-ca " + certs.path("ca.pem") +
                           " --tls-cert " + certs.path("client.pem") + " --tls-key " +
                           certs.path("client.key") + " list");
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST(Tls, MissingOrHalfGivenFilesAreErrorsNamingTheFlag) {
  server::ServerConfig config;
  config.tls_cert_file = "/nonexistent/server.pem";
  config.tls_key_file = "/nonexistent/server.key";
  auto creds = server::server_credentials(config);
  ASSERT_FALSE(creds.ok());
  EXPECT_NE(creds.status().message().find("--tls-cert"), std::string::npos)
      << creds.status().message();
  config.tls_key_file.clear();
  creds = server::server_credentials(config);
  ASSERT_FALSE(creds.ok());
  EXPECT_NE(creds.status().message().find("both"), std::string::npos);
}

}  // namespace
}  // namespace hvc
