// A replica behind a proxy: its shared session ids begin with its name (the route the proxy
// takes, deploy/nginx/README.md), and names outside the alphabet are refused.
#include <gtest/gtest.h>

#include "server/server_support.h"

namespace hvc {
namespace {

namespace v1 = hvcast::v1;

std::string create_session(testing::TestServer& server) {
  grpc::ClientContext ctx;
  testing::set_deadline(ctx, 30);
  v1::CreateSessionRequest req;
  req.set_scene("hcn-hnc");
  v1::SessionTokens tokens;
  const grpc::Status s = server.stub()->CreateSession(&ctx, req, &tokens);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return tokens.session_id();
}

TEST(Replica, SharedSessionIdsBeginWithTheReplicasName) {
  server::ServerConfig config;
  config.replica_id = "gpu-7";
  testing::TestServer named(config);
  EXPECT_EQ(create_session(named).rfind("gpu-7.", 0), 0u);
  testing::TestServer alone;
  EXPECT_EQ(create_session(alone).find('.'), std::string::npos) << "no name, no prefix";
}

TEST(Replica, NamesOutsideTheAlphabetAreRefusedNamingTheFlag) {
  for (const char* good : {"r1", "gpu-node-12", "a"})
    EXPECT_TRUE(server::check_replica_id(good).ok());
  for (const char* bad :
       {"", "R1", "r.1", "r/1", "replica_1", "0123456789012345678901234567890123"}) {
    const Status s = server::check_replica_id(bad);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_NE(s.message().find("--replica-id"), std::string::npos);
  }
}

}  // namespace
}  // namespace hvc
