// Bearer-token authentication: the token file reader, the constant-time token set, the
// processor on its own, and a TLS server with --auth-tokens seen through the client library
// (every Animator method, health and reflection, with and without the exemptions), plus the
// real binaries' exit status for bad token files.
#include "lipcart/server/auth.h"

#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <future>
#include <regex>
#include <string>

#include "http_get.h"
#include "lipcart/client/channel.h"
#include "subprocess.h"
#include "test_pki.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using namespace std::chrono_literals;
using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;
using testing::Subprocess;
using testing::TestPki;
using testing::ToClientPhones;

const std::string kGood = "lipcart-test-token-0123456789abcdef";
const std::string kOther = "another-accepted-token-fedcba9876";
const std::string kWrong = "lipcart-test-token-0123456789abcdeX";  // differs in the last byte

const TestPki& Pki() {
  static const TestPki pki;
  return pki;
}

// --- TokenSet and the token file ----------------------------------------------------------

TEST(TokenSet, MatchesExactlyTheTokensAndNothingNearThem) {
  auto set = TokenSet::FromTokens({kGood, kOther});
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  EXPECT_TRUE(set->Contains(kGood));
  EXPECT_TRUE(set->Contains(kOther));
  EXPECT_FALSE(set->Contains(kWrong));
  EXPECT_FALSE(set->Contains(kGood.substr(0, kGood.size() - 1)));  // a prefix
  EXPECT_FALSE(set->Contains(kGood + "0"));                        // longer
  EXPECT_FALSE(set->Contains(kGood + std::string(1, '\0')));       // zero padding is not a match
  EXPECT_FALSE(set->Contains(""));
  EXPECT_FALSE(set->Contains(std::string(kMaxTokenBytes + 1, 'a')));
  auto empty = TokenSet::FromTokens({""});
  EXPECT_FALSE(empty.ok());
}

class TokenFile : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(Pki().error(), ""); }
  // Reads a token file with `text` and `mode`; the status message when it fails, else "".
  std::string Error(const std::string& text, unsigned mode = 0600) {
    const auto path = Pki().WriteFile("tokens.txt", text, mode);
    warnings_.clear();
    auto set = ReadTokenFile(path.string(), &warnings_);
    if (set.ok()) return "";
    EXPECT_EQ(set.status().code(), StatusCode::kInvalidArgument);
    return set.status().message();
  }
  std::vector<std::string> warnings_;
};

TEST_F(TokenFile, SkipsCommentsAndBlankLinesAndTrimsSpaces) {
  const auto path = Pki().WriteFile(
      "tokens.txt", "# lipcart tokens\n\n   " + kGood + "  \r\n  # " + kWrong + "\n" + kOther);
  auto set = ReadTokenFile(path.string(), nullptr);
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  EXPECT_EQ(set->size(), 2u);
  EXPECT_TRUE(set->Contains(kGood));
  EXPECT_TRUE(set->Contains(kOther));
  EXPECT_FALSE(set->Contains(kWrong));  // it was a comment
}

TEST_F(TokenFile, EveryBadFileIsRefusedWithItsLineAndNeverTheToken) {
  EXPECT_NE(Error("").find("no tokens"), std::string::npos);
  EXPECT_NE(Error("# only a comment\n\n").find("no tokens"), std::string::npos);
  const std::string short_error = Error("# c\nshort-token\n");
  EXPECT_NE(short_error.find("line 2: the token is 11 characters"), std::string::npos)
      << short_error;
  EXPECT_EQ(short_error.find("short-token"), std::string::npos) << short_error;
  const std::string space_error = Error(kGood + "\nhas a space in the middle\n");
  EXPECT_NE(space_error.find("line 2: character 4 is not a token character"), std::string::npos)
      << space_error;
  EXPECT_NE(Error(std::string(kMaxTokenBytes + 1, 'a')).find("line 1: the token is 513"),
            std::string::npos);
  const std::string duplicate = Error(kGood + "\n" + kOther + "\n" + kGood + "\n");
  EXPECT_NE(duplicate.find("line 3: the same token as line 1"), std::string::npos) << duplicate;
  EXPECT_EQ(duplicate.find(kGood), std::string::npos) << duplicate;
  EXPECT_NE(Error(kGood, 0602).find("writable by every user"), std::string::npos);
  EXPECT_NE(Error(kGood, 0620).find("writable by its group"), std::string::npos);  // umask 002
  auto missing = ReadTokenFile((Pki().dir() / "no-such-file").string(), nullptr);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("no-such-file: cannot read"), std::string::npos);
  // Readable by all: accepted, with a warning.
  EXPECT_EQ(Error(kGood, 0644), "");
  ASSERT_EQ(warnings_.size(), 1u);
  EXPECT_NE(warnings_[0].find("readable by every user"), std::string::npos);
  EXPECT_EQ(Error(kGood, 0600), "");
  EXPECT_TRUE(warnings_.empty());
}

// --- The processor on its own --------------------------------------------------------------

grpc::Status RunProcessor(BearerTokenProcessor& processor,
                          const std::vector<std::pair<std::string, std::string>>& metadata,
                          grpc::AuthMetadataProcessor::OutputMetadata* consumed) {
  grpc::AuthMetadataProcessor::InputMetadata in;
  for (const auto& [k, v] : metadata) in.emplace(k, v);
  grpc::AuthMetadataProcessor::OutputMetadata response;
  return processor.Process(in, nullptr, consumed, &response);
}

TEST(BearerTokenProcessor, AcceptsOnlyOneWellFormedKnownTokenAndConsumesIt) {
  auto set = TokenSet::FromTokens({kGood});
  ASSERT_TRUE(set.ok());
  BearerTokenProcessor processor(std::move(set).value(), {}, nullptr);
  const std::string path = "/lipcart.v1.Animator/GetModelInfo";
  grpc::AuthMetadataProcessor::OutputMetadata consumed;
  EXPECT_TRUE(
      RunProcessor(processor, {{":path", path}, {"authorization", "Bearer " + kGood}}, &consumed)
          .ok());
  ASSERT_EQ(consumed.size(), 1u);
  EXPECT_EQ(consumed.begin()->first, "authorization");
  // The scheme is case-insensitive (RFC 7235).
  EXPECT_TRUE(
      RunProcessor(processor, {{":path", path}, {"authorization", "bearer " + kGood}}, &consumed)
          .ok());
  for (const auto& metadata : std::vector<std::vector<std::pair<std::string, std::string>>>{
           {{":path", path}},
           {{":path", path}, {"authorization", kGood}},
           {{":path", path}, {"authorization", "Basic " + kGood}},
           {{":path", path}, {"authorization", "Bearer " + kWrong}},
           {{":path", path}, {"authorization", "Bearer "}},
           {{":path", path}, {"authorization", "Bearer " + kGood}, {"authorization", "x"}},
           {{":path", "/grpc.health.v1.Health/Check"}},  // not exempt unless asked
       }) {
    grpc::AuthMetadataProcessor::OutputMetadata none;
    const grpc::Status st = RunProcessor(processor, metadata, &none);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_EQ(st.error_message().find(kGood), std::string::npos) << st.error_message();
    EXPECT_EQ(st.error_message().find(kWrong), std::string::npos) << st.error_message();
    EXPECT_TRUE(none.empty());
  }
  BearerTokenProcessor exempting(*TokenSet::FromTokens({kGood}), {true, true}, nullptr);
  grpc::AuthMetadataProcessor::OutputMetadata none;
  EXPECT_TRUE(RunProcessor(exempting, {{":path", "/grpc.health.v1.Health/Watch"}}, &none).ok());
  EXPECT_TRUE(RunProcessor(exempting,
                           {{":path",
                             "/grpc.reflection.v1alpha.ServerReflection/"
                             "ServerReflectionInfo"}},
                           &none)
                  .ok());
  EXPECT_FALSE(RunProcessor(exempting, {{":path", path}}, &none).ok());
  // A look-alike path is not the health service.
  EXPECT_FALSE(RunProcessor(exempting, {{":path", "/grpc.health.v1.HealthX/Check"}}, &none).ok());
}

// --- A TLS server with --auth-tokens, through the client library ---------------------------

Options AuthOptions(bool exempt_health, bool exempt_reflection) {
  Options o;
  o.tls_cert_path = Pki().cert("server").string();
  o.tls_key_path = Pki().key("server").string();
  o.auth_tokens_path = Pki().WriteFile("server-tokens.txt", kGood + "\n" + kOther + "\n").string();
  o.auth_exempt_health = exempt_health;
  o.auth_exempt_reflection = exempt_reflection;
  return o;
}

client::ClientOptions TlsOptions(const std::string& token) {
  client::ClientOptions o;
  o.use_tls = true;
  o.tls_root_certs_pem = Pki().CertPem("server-ca");
  o.bearer_token = token;
  o.default_deadline = 10s;
  return o;
}

client::Client TlsClient(int port, const std::string& token) {
  auto c = client::Client::Connect("127.0.0.1:" + std::to_string(port), TlsOptions(token));
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return std::move(c).value();
}

// Every Animator method with this client: GetModelInfo, Animate, AnimateStream.
std::vector<client::Status> CallEveryMethod(const client::Client& c) {
  const Model& model = SmallSynthesizer()->model();
  const auto phones = ToClientPhones(model, HelloWorld(model, 1));
  std::vector<client::Status> out;
  out.push_back(c.Info().status());
  out.push_back(c.Animate(phones).status());
  auto session = c.StartSession();
  if (!session.ok()) {
    out.push_back(session.status());
  } else {
    (void)session->Push(phones);
    (void)session->Finish();
    out.push_back(session->ReceiveAll([](const client::Chunk&) { return client::Status(); }));
  }
  return out;
}

// ServerReflectionInfo with one list_services request (field 7, empty string), as a unary
// call on the bidi method: the reply holds the service names.
grpc::Status ListServices(int port, const std::string& token, std::string* reply) {
  auto channel = client::CreateChannel("127.0.0.1:" + std::to_string(port), TlsOptions(token));
  EXPECT_TRUE(channel.ok()) << channel.status().ToString();
  grpc::GenericStub stub(*channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + 10s);
  const std::string request("\x3a\x00", 2);
  grpc::Slice slice(request);
  grpc::ByteBuffer in(&slice, 1), out;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                 grpc::StubOptions(), &in, &out,
                 [&done](grpc::Status s) { done.set_value(std::move(s)); });
  grpc::Status st = done.get_future().get();
  std::vector<grpc::Slice> slices;
  if (st.ok() && out.Dump(&slices).ok()) {
    for (const auto& s : slices) reply->append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  return st;
}

TEST(BearerAuth, EveryMethodNeedsAnAcceptedTokenAndRefusalsDoNotStopTheServer) {
  ASSERT_EQ(Pki().error(), "");
  Options options = AuthOptions(false, false);
  options.metrics_address = "127.0.0.1:0";
  auto server = StartTestServer(options);
  ASSERT_NE(server.server, nullptr);
  const int port = server.server->port();
  const std::string kRefused = "lipcart_calls_finished_total{code=\"UNAUTHENTICATED\"}";
  const double refused_before = testing::PrometheusSample(
      testing::HttpGet(server.server->metrics_port(), "/metrics"), kRefused);
  const auto good = TlsClient(port, kGood);
  for (const auto& token : {std::string(), kWrong, std::string("x")}) {
    SCOPED_TRACE("token '" + token + "'");
    const auto statuses = CallEveryMethod(TlsClient(port, token));
    for (const auto& st : statuses) {
      EXPECT_EQ(st.code(), client::Code::kUnauthenticated) << st.ToString();
      if (!token.empty()) {
        EXPECT_EQ(st.message().find(token), std::string::npos) << st.message();
      }
    }
    auto health = TlsClient(port, token).Health();
    EXPECT_EQ(health.status().code(), client::Code::kUnauthenticated);
    std::string reply;
    EXPECT_EQ(ListServices(port, token, &reply).error_code(), grpc::StatusCode::UNAUTHENTICATED);
    // Still serving the good client, on the same connection as before.
    for (const auto& st : CallEveryMethod(good)) EXPECT_TRUE(st.ok()) << st.ToString();
  }
  // Either accepted token works; health and reflection too.
  for (const auto& token : {kGood, kOther}) {
    for (const auto& st : CallEveryMethod(TlsClient(port, token))) {
      EXPECT_TRUE(st.ok()) << st.ToString();
    }
  }
  auto health = good.Health();
  ASSERT_TRUE(health.ok()) << health.status().ToString();
  EXPECT_EQ(*health, "SERVING");
  std::string reply;
  EXPECT_TRUE(ListServices(port, kGood, &reply).ok());
  EXPECT_NE(reply.find("lipcart.v1.Animator"), std::string::npos);
  // Every refusal above is counted: 3 tokens x (3 Animator calls + health + reflection).
  const double refused_after = testing::PrometheusSample(
      testing::HttpGet(server.server->metrics_port(), "/metrics"), kRefused);
  EXPECT_EQ(refused_after - (std::isnan(refused_before) ? 0 : refused_before), 15.0);
}

TEST(BearerAuth, ReloadingTheTokenFileSwapsTheTokensAndABadFileKeepsTheOldOnes) {
  ASSERT_EQ(Pki().error(), "");
  Options options = AuthOptions(false, false);
  options.auth_tokens_path = Pki().WriteFile("rotating-tokens.txt", kGood + "\n").string();
  auto server = StartTestServer(options);
  ASSERT_NE(server.server, nullptr);
  const int port = server.server->port();
  EXPECT_TRUE(TlsClient(port, kGood).Info().ok());
  EXPECT_EQ(TlsClient(port, kOther).Info().status().code(), client::Code::kUnauthenticated);

  Pki().WriteFile("rotating-tokens.txt", kOther + "\n");
  ASSERT_TRUE(server.server->ReloadTokens().ok());
  EXPECT_EQ(TlsClient(port, kGood).Info().status().code(), client::Code::kUnauthenticated);
  EXPECT_TRUE(TlsClient(port, kOther).Info().ok());

  // A bad file: an error naming it and the line, and the tokens in force stay.
  Pki().WriteFile("rotating-tokens.txt", kOther + "\nabc\n");
  const Status bad = server.server->ReloadTokens();
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("rotating-tokens.txt line 2"), std::string::npos) << bad.message();
  EXPECT_NE(bad.message().find("stay in force"), std::string::npos) << bad.message();
  EXPECT_TRUE(TlsClient(port, kOther).Info().ok());
  EXPECT_EQ(TlsClient(port, kGood).Info().status().code(), client::Code::kUnauthenticated);
}

TEST(BearerAuth, AServerWithoutATokenFileHasNothingToReload) {
  auto server = StartTestServer(Options{});
  ASSERT_NE(server.server, nullptr);
  EXPECT_EQ(server.server->ReloadTokens().code(), StatusCode::kFailedPrecondition);
}

TEST(BearerAuth, HealthAndReflectionNeedNoTokenOnlyWhenExempted) {
  ASSERT_EQ(Pki().error(), "");
  for (const bool health_exempt : {false, true}) {
    for (const bool reflection_exempt : {false, true}) {
      SCOPED_TRACE("health exempt " + std::to_string(health_exempt) + ", reflection exempt " +
                   std::to_string(reflection_exempt));
      auto server = StartTestServer(AuthOptions(health_exempt, reflection_exempt));
      ASSERT_NE(server.server, nullptr);
      const int port = server.server->port();
      const auto anonymous = TlsClient(port, "");
      auto health = anonymous.Health();
      if (health_exempt) {
        ASSERT_TRUE(health.ok()) << health.status().ToString();
        EXPECT_EQ(*health, "SERVING");
      } else {
        EXPECT_EQ(health.status().code(), client::Code::kUnauthenticated);
      }
      std::string reply;
      const grpc::Status listed = ListServices(port, "", &reply);
      if (reflection_exempt) {
        EXPECT_TRUE(listed.ok()) << listed.error_message();
        EXPECT_NE(reply.find("lipcart.v1.Animator"), std::string::npos);
      } else {
        EXPECT_EQ(listed.error_code(), grpc::StatusCode::UNAUTHENTICATED);
      }
      // The exemptions never open the Animator itself.
      for (const auto& st : CallEveryMethod(anonymous)) {
        EXPECT_EQ(st.code(), client::Code::kUnauthenticated) << st.ToString();
      }
    }
  }
}

TEST(BearerAuth, TokensWithoutTlsOrExemptionsWithoutTokensAreRejectedAtStart) {
  ASSERT_EQ(Pki().error(), "");
  for (int c = 0; c < 3; ++c) {
    Options o = AuthOptions(c == 1, false);
    if (c == 0 || c == 1) o.tls_cert_path = o.tls_key_path = "";  // plaintext
    if (c == 1 || c == 2) o.auth_tokens_path.clear();
    if (c == 2) o.auth_exempt_reflection = true;
    o.listen_address = "127.0.0.1:0";
    o.log_level = "off";
    ModelRegistry registry;
    ASSERT_TRUE(registry.Add("small", SmallSynthesizer()).ok());
    auto server = Server::BuildAndStart(o, std::move(registry));
    ASSERT_FALSE(server.ok()) << "case " << c;
    EXPECT_EQ(server.status().code(), StatusCode::kInvalidArgument);
    const std::string expected =
        c == 0 ? "--auth-tokens needs TLS" : "only apply with --auth-tokens";
    EXPECT_NE(server.status().message().find(expected), std::string::npos)
        << server.status().ToString();
  }
}

// --- The real binaries ---------------------------------------------------------------------

// Runs `argv` to its end; returns the exit status and sets *output.
int RunToExit(const std::vector<std::string>& argv, std::string* output) {
  std::string error;
  auto child = Subprocess::Spawn(argv, &error);
  if (!child) {
    *output = error;
    return -1;
  }
  const auto status = child->WaitExit(20s);
  child->WaitForOutput([](const std::string&) { return false; }, 2s);  // until EOF
  *output = child->output();
  return status.value_or(-1);
}

TEST(AuthBinaries, ABadTokenFileExitsTwoWithAMessageNamingTheFileAndLine) {
  ASSERT_EQ(Pki().error(), "");
  const std::string model = LIPCART_SOURCE_DIR "/models/default/model.lcm";
  const std::vector<std::string> server = {LIPCART_SERVER_BIN,
                                           "--listen",
                                           "127.0.0.1:0",
                                           "--model",
                                           model,
                                           "--tls-cert",
                                           Pki().cert("server").string(),
                                           "--tls-key",
                                           Pki().key("server").string()};
  std::string output;
  auto with = [&](std::vector<std::string> argv, const std::vector<std::string>& extra) {
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  const auto empty = Pki().WriteFile("empty-tokens.txt", "# nothing\n");
  EXPECT_EQ(RunToExit(with(server, {"--auth-tokens", empty.string()}), &output), 2);
  EXPECT_NE(output.find("empty-tokens.txt: no tokens"), std::string::npos) << output;
  const auto short_token = Pki().WriteFile("short-tokens.txt", kGood + "\n\nabc\n");
  EXPECT_EQ(RunToExit(with(server, {"--auth-tokens", short_token.string()}), &output), 2);
  EXPECT_NE(output.find("short-tokens.txt line 3: the token is 3 characters"), std::string::npos)
      << output;
  EXPECT_EQ(RunToExit({LIPCART_SERVER_BIN, "--listen", "127.0.0.1:0", "--model", model,
                       "--auth-tokens", short_token.string()},
                      &output),
            2);
  EXPECT_NE(output.find("--auth-tokens needs TLS"), std::string::npos) << output;

  // The client: a token file with two tokens, with none, and a token without TLS.
  const std::vector<std::string> info = {LIPCART_CLIENT_BIN, "info",
                                         "--server",         "127.0.0.1:1",
                                         "--tls-ca",         Pki().cert("server-ca").string()};
  const auto two = Pki().WriteFile("client-two.txt", kGood + "\n" + kOther + "\n");
  EXPECT_EQ(RunToExit(with(info, {"--token-file", two.string()}), &output), 2);
  EXPECT_NE(output.find("client-two.txt line 2: a second token"), std::string::npos) << output;
  EXPECT_EQ(RunToExit(with(info, {"--token-file", empty.string()}), &output), 2);
  EXPECT_NE(output.find("no token"), std::string::npos) << output;
  const auto one = Pki().WriteFile("client-one.txt", kGood + "\n");
  EXPECT_EQ(RunToExit({LIPCART_CLIENT_BIN, "health", "--server", "127.0.0.1:1", "--token-file",
                       one.string()},
                      &output),
            2);
  EXPECT_NE(output.find("plaintext"), std::string::npos) << output;
  EXPECT_EQ(output.find(kGood), std::string::npos) << output;
}

TEST(AuthBinaries, TheClientCliTalksToAnMtlsTokenServerWithItsConnectionFlags) {
  ASSERT_EQ(Pki().error(), "");
  Options options = AuthOptions(false, false);
  options.tls_client_ca_path = Pki().cert("client-ca").string();
  auto server = StartTestServer(options);
  ASSERT_NE(server.server, nullptr);
  const auto token = Pki().WriteFile("cli-token.txt", "# the client's token\n" + kGood + "\n");
  const std::vector<std::string> base = {
      LIPCART_CLIENT_BIN, "info",
      "--server",         "127.0.0.1:" + std::to_string(server.server->port()),
      "--tls-ca",         Pki().cert("server-ca").string()};
  auto with = [&](const std::vector<std::string>& extra) {
    auto argv = base;
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  const std::vector<std::string> cert = {"--tls-cert", Pki().cert("client").string(), "--tls-key",
                                         Pki().key("client").string()};
  std::string output;
  auto all = cert;
  all.insert(all.end(), {"--token-file", token.string()});
  EXPECT_EQ(RunToExit(with(all), &output), 0) << output;
  EXPECT_NE(output.find("model        small (default)"), std::string::npos) << output;
  // Without the token: UNAUTHENTICATED, exit 1 (a server-side refusal).
  EXPECT_EQ(RunToExit(with(cert), &output), 1) << output;
  EXPECT_NE(output.find("UNAUTHENTICATED"), std::string::npos) << output;
  // Without the certificate: the handshake fails, UNAVAILABLE.
  EXPECT_EQ(RunToExit(with({"--token-file", token.string()}), &output), 1) << output;
  EXPECT_NE(output.find("UNAVAILABLE"), std::string::npos) << output;
}

TEST(AuthBinaries, TheLoadTesterUsesTheSameConnectionFlags) {
  ASSERT_EQ(Pki().error(), "");
  auto server = StartTestServer(AuthOptions(false, false));
  ASSERT_NE(server.server, nullptr);
  const auto token = Pki().WriteFile("load-token.txt", kGood + "\n");
  // Two calls, however long they take: under TSan, 0.5 s of load finished none.
  const std::vector<std::string> load = {LIPCART_CLIENT_BIN,
                                         "load",
                                         "--server",
                                         "127.0.0.1:" + std::to_string(server.server->port()),
                                         "--tls-ca",
                                         Pki().cert("server-ca").string(),
                                         "--concurrency",
                                         "2",
                                         "--max-calls",
                                         "2",
                                         "--duration",
                                         "60",
                                         "--json"};
  std::string output;
  auto with_token = load;
  with_token.insert(with_token.end(), {"--token-file", token.string()});
  EXPECT_EQ(RunToExit(with_token, &output), 0) << output;
  EXPECT_NE(output.find("\"errors\": {}"), std::string::npos) << output;
  std::smatch ok_calls;
  ASSERT_TRUE(std::regex_search(output, ok_calls, std::regex(R"("calls_ok": (\d+))"))) << output;
  EXPECT_EQ(std::stoi(ok_calls[1].str()), 2) << output;
  EXPECT_EQ(RunToExit(load, &output), 1) << output;
  EXPECT_NE(output.find("UNAUTHENTICATED"), std::string::npos) << output;
}

TEST(AuthBinaries, SighupMakesTheRunningServerReloadItsTokenFile) {
  ASSERT_EQ(Pki().error(), "");
  const auto tokens = Pki().WriteFile("sighup-tokens.txt", kGood + "\n");
  std::string error;
  auto child = Subprocess::Spawn(
      {LIPCART_SERVER_BIN, "--listen", "127.0.0.1:0", "--model",
       LIPCART_SOURCE_DIR "/models/default/model.lcm", "--tls-cert", Pki().cert("server").string(),
       "--tls-key", Pki().key("server").string(), "--auth-tokens", tokens.string()},
      &error);
  ASSERT_NE(child, nullptr) << error;
  static const std::regex kListening(R"(listening on \S+ \(port (\d+),)");
  std::smatch m;
  std::string output;
  ASSERT_TRUE(child->WaitForOutput(
      [&](const std::string& s) {
        output = s;
        return std::regex_search(output, m, kListening);
      },
      20s))
      << child->output();
  const int port = std::stoi(m[1].str());
  EXPECT_TRUE(TlsClient(port, kGood).Info().ok());

  Pki().WriteFile("sighup-tokens.txt", kOther + "\n");
  ASSERT_TRUE(child->Signal(SIGHUP));
  ASSERT_TRUE(child->WaitForOutput(
      [](const std::string& s) { return s.find("bearer tokens reloaded") != std::string::npos; },
      10s))
      << child->output();
  EXPECT_EQ(TlsClient(port, kGood).Info().status().code(), client::Code::kUnauthenticated);
  EXPECT_TRUE(TlsClient(port, kOther).Info().ok());

  // A bad file is logged, and the server keeps running with the tokens it had.
  Pki().WriteFile("sighup-tokens.txt", "abc\n");
  ASSERT_TRUE(child->Signal(SIGHUP));
  ASSERT_TRUE(child->WaitForOutput(
      [](const std::string& s) { return s.find("SIGHUP: ") != std::string::npos; }, 10s))
      << child->output();
  EXPECT_NE(child->output().find("sighup-tokens.txt line 1"), std::string::npos) << child->output();
  EXPECT_TRUE(TlsClient(port, kOther).Info().ok());
  ASSERT_TRUE(child->Signal(SIGTERM));
  EXPECT_EQ(child->WaitExit(20s), std::optional<int>(0)) << child->output();
}

}  // namespace
}  // namespace lipcart::server
