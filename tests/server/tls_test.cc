// TLS: a self-signed localhost certificate made with the openssl CLI at test time (openssl is
// installed by deploy/install-deps.sh, so its absence is a failure, not a skip).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_pki.h"
#include "test_server.h"

namespace lipcart::server {
namespace {

using testing::HelloWorld;
using testing::ReadText;
using testing::SmallSynthesizer;
using testing::StartTestServer;
using testing::TestPki;
using testing::ToClientPhones;
namespace fs = std::filesystem;

// A temporary directory holding cert.pem and key.pem for CN/SAN localhost; removed with it.
class TlsFiles {
 public:
  TlsFiles() {
    char tmpl[] = "/tmp/lipcart-tls-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) return;
    dir_ = tmpl;
    const std::string command =
        "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 1"
        " -subj /CN=localhost -addext subjectAltName=DNS:localhost,IP:127.0.0.1"
        " -keyout " +
        key().string() + " -out " + cert().string() + " >" + (dir_ / "openssl.log").string() +
        " 2>&1";
    exit_code_ = std::system(command.c_str());
  }
  ~TlsFiles() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  // Empty when openssl worked; otherwise what went wrong.
  std::string error() const {
    if (dir_.empty()) return "cannot create a temporary directory";
    if (exit_code_ != 0 || !fs::exists(cert()) || !fs::exists(key())) {
      return "openssl (installed by deploy/install-deps.sh) failed with status " +
             std::to_string(exit_code_) + ": " + ReadText(dir_ / "openssl.log");
    }
    return "";
  }
  fs::path cert() const { return dir_ / "cert.pem"; }
  fs::path key() const { return dir_ / "key.pem"; }

 private:
  fs::path dir_;
  int exit_code_ = -1;
};

TEST(ServerTls, AnimatesOverTlsAndRejectsPlaintextClients) {
  TlsFiles files;
  ASSERT_EQ(files.error(), "");
  Options options;
  options.tls_cert_path = files.cert().string();
  options.tls_key_path = files.key().string();
  auto tls = StartTestServer(options);
  ASSERT_NE(tls.server, nullptr);
  auto plain = StartTestServer();
  ASSERT_NE(plain.server, nullptr);
  const Model& model = SmallSynthesizer()->model();
  const auto phones = ToClientPhones(model, HelloWorld(model, 2));

  client::ClientOptions tls_options;
  tls_options.use_tls = true;
  tls_options.tls_root_certs_pem = ReadText(files.cert());
  tls_options.default_deadline = std::chrono::seconds(10);
  // "localhost" is the name the certificate is for.
  auto tls_client =
      client::Client::Connect("localhost:" + std::to_string(tls.server->port()), tls_options);
  ASSERT_TRUE(tls_client.ok()) << tls_client.status().ToString();
  auto over_tls = tls_client->Animate(phones);
  ASSERT_TRUE(over_tls.ok()) << over_tls.status().ToString();

  client::ClientOptions plain_options;
  plain_options.default_deadline = std::chrono::seconds(10);
  auto plain_client =
      client::Client::Connect("127.0.0.1:" + std::to_string(plain.server->port()), plain_options);
  ASSERT_TRUE(plain_client.ok());
  auto over_plaintext = plain_client->Animate(phones);
  ASSERT_TRUE(over_plaintext.ok()) << over_plaintext.status().ToString();

  ASSERT_GT(over_tls->num_frames(), 0);
  EXPECT_EQ(over_tls->marker_names, over_plaintext->marker_names);
  ASSERT_EQ(over_tls->values.size(), over_plaintext->values.size());
  EXPECT_EQ(std::memcmp(over_tls->values.data(), over_plaintext->values.data(),
                        over_tls->values.size() * sizeof(float)),
            0);

  // A plaintext client cannot talk to the TLS port: the handshake fails, so UNAVAILABLE.
  auto wrong =
      client::Client::Connect("127.0.0.1:" + std::to_string(tls.server->port()), plain_options);
  ASSERT_TRUE(wrong.ok());
  auto refused = wrong->Info();
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), client::Code::kUnavailable) << refused.status().ToString();
  // Nor does a TLS client that does not trust the certificate (the system roots do not).
  client::ClientOptions untrusting = tls_options;
  untrusting.tls_root_certs_pem.clear();
  auto untrusted =
      client::Client::Connect("localhost:" + std::to_string(tls.server->port()), untrusting);
  ASSERT_TRUE(untrusted.ok());
  EXPECT_EQ(untrusted->Info().status().code(), client::Code::kUnavailable);
}

TEST(ServerTls, ACertificateWithoutAKeyIsRejectedAtStart) {
  TlsFiles files;
  ASSERT_EQ(files.error(), "");
  ModelRegistry registry;
  ASSERT_TRUE(registry.Add("small", SmallSynthesizer()).ok());
  Options options;
  options.listen_address = "127.0.0.1:0";
  options.log_level = "warn";
  options.tls_cert_path = files.cert().string();
  auto server = Server::BuildAndStart(options, std::move(registry));
  ASSERT_FALSE(server.ok());
  EXPECT_EQ(server.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(server.status().message().find("both a certificate and a key"), std::string::npos)
      << server.status().ToString();

  // A key path that does not exist is named in the error.
  ModelRegistry registry2;
  ASSERT_TRUE(registry2.Add("small", SmallSynthesizer()).ok());
  options.tls_key_path = (files.cert().parent_path() / "missing-key.pem").string();
  auto missing = Server::BuildAndStart(options, std::move(registry2));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("missing-key.pem"), std::string::npos)
      << missing.status().ToString();
}

// One PKI for every test below (openssl takes ~0.5 s to make it).
const TestPki& Pki() {
  static const TestPki pki;
  return pki;
}

Options MutualTlsOptions() {
  Options options;
  options.tls_cert_path = Pki().cert("server").string();
  options.tls_key_path = Pki().key("server").string();
  options.tls_client_ca_path = Pki().cert("client-ca").string();
  return options;
}

// A TLS client trusting server-ca, presenting `client_cert` ("" = no certificate).
client::Result<client::Client> TlsClient(int port, const std::string& client_cert) {
  client::ClientOptions o;
  o.use_tls = true;
  o.tls_root_certs_pem = Pki().CertPem("server-ca");
  if (!client_cert.empty()) {
    o.tls_client_cert_pem = Pki().CertPem(client_cert);
    o.tls_client_key_pem = Pki().KeyPem(client_cert);
  }
  o.default_deadline = std::chrono::seconds(10);
  return client::Client::Connect("127.0.0.1:" + std::to_string(port), o);
}

// Whether GetModelInfo over a fresh connection with `client_cert` works: the server still
// serves the good client after each refusal.
void ExpectServesAValidClient(int port) {
  auto good = TlsClient(port, "client");
  ASSERT_TRUE(good.ok()) << good.status().ToString();
  auto info = good->Info();
  EXPECT_TRUE(info.ok()) << info.status().ToString();
}

TEST(MutualTls, AClientCertificateFromTheClientCaIsAcceptedForEveryMethod) {
  ASSERT_EQ(Pki().error(), "");
  auto server = StartTestServer(MutualTlsOptions());
  ASSERT_NE(server.server, nullptr);
  auto c = TlsClient(server.server->port(), "client");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  auto info = c->Info();
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  EXPECT_EQ(info->name, "small");
  const auto phones =
      ToClientPhones(SmallSynthesizer()->model(), HelloWorld(SmallSynthesizer()->model(), 1));
  auto frames = c->Animate(phones);
  ASSERT_TRUE(frames.ok()) << frames.status().ToString();
  EXPECT_GT(frames->num_frames(), 0);
  auto health = c->Health();
  ASSERT_TRUE(health.ok()) << health.status().ToString();
  EXPECT_EQ(*health, "SERVING");
}

TEST(MutualTls, NoUnknownOrExpiredClientCertificateGetsThroughAndTheServerKeepsServing) {
  ASSERT_EQ(Pki().error(), "");
  auto server = StartTestServer(MutualTlsOptions());
  ASSERT_NE(server.server, nullptr);
  const int port = server.server->port();
  // No certificate, one from a CA the server does not trust, one past its validity: each
  // handshake fails, which a client sees as UNAVAILABLE (the call never reaches the server).
  for (const std::string cert : {"", "other-client", "expired-client"}) {
    SCOPED_TRACE("client certificate '" + cert + "'");
    auto c = TlsClient(port, cert);
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    auto info = c->Info();
    ASSERT_FALSE(info.ok());
    EXPECT_EQ(info.status().code(), client::Code::kUnavailable) << info.status().ToString();
    ExpectServesAValidClient(port);
  }
  // A plaintext client fails the same way.
  client::ClientOptions plain;
  plain.default_deadline = std::chrono::seconds(10);
  auto p = client::Client::Connect("127.0.0.1:" + std::to_string(port), plain);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->Info().status().code(), client::Code::kUnavailable);
  ExpectServesAValidClient(port);
}

TEST(ServerTls, AnExpiredServerCertificateIsRejectedByTheClient) {
  ASSERT_EQ(Pki().error(), "");
  Options options;
  options.tls_cert_path = Pki().cert("expired-server").string();
  options.tls_key_path = Pki().key("expired-server").string();
  auto server = StartTestServer(options);
  ASSERT_NE(server.server, nullptr);
  auto c = TlsClient(server.server->port(), "");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  auto info = c->Info();
  ASSERT_FALSE(info.ok());
  EXPECT_EQ(info.status().code(), client::Code::kUnavailable) << info.status().ToString();

  // The same names from a certificate in its validity period are fine: the dates are what
  // failed, not the chain or the names.
  Options valid;
  valid.tls_cert_path = Pki().cert("server").string();
  valid.tls_key_path = Pki().key("server").string();
  auto good_server = StartTestServer(valid);
  ASSERT_NE(good_server.server, nullptr);
  auto good = TlsClient(good_server.server->port(), "");
  ASSERT_TRUE(good.ok());
  auto good_info = good->Info();
  EXPECT_TRUE(good_info.ok()) << good_info.status().ToString();
}

TEST(ServerTls, TheServerNameOverrideChecksTheCertificateAgainstAnotherName) {
  ASSERT_EQ(Pki().error(), "");
  Options options;
  options.tls_cert_path = Pki().cert("server").string();
  options.tls_key_path = Pki().key("server").string();
  auto server = StartTestServer(options);
  ASSERT_NE(server.server, nullptr);
  client::ClientOptions o;
  o.use_tls = true;
  o.tls_root_certs_pem = Pki().CertPem("server-ca");
  o.default_deadline = std::chrono::seconds(10);
  const std::string address = "127.0.0.1:" + std::to_string(server.server->port());
  o.tls_server_name = "localhost";  // in the certificate
  auto named = client::Client::Connect(address, o);
  ASSERT_TRUE(named.ok());
  auto info = named->Info();
  EXPECT_TRUE(info.ok()) << info.status().ToString();
  o.tls_server_name = "not-the-server.example";  // not in it
  auto misnamed = client::Client::Connect(address, o);
  ASSERT_TRUE(misnamed.ok());
  EXPECT_EQ(misnamed->Info().status().code(), client::Code::kUnavailable);
}

TEST(MutualTls, AClientCaWithoutTlsOrANonPemFileIsRejectedAtStart) {
  ASSERT_EQ(Pki().error(), "");
  ModelRegistry registry;
  ASSERT_TRUE(registry.Add("small", SmallSynthesizer()).ok());
  Options options;
  options.listen_address = "127.0.0.1:0";
  options.log_level = "warn";
  options.tls_client_ca_path = Pki().cert("client-ca").string();
  auto server = Server::BuildAndStart(options, std::move(registry));
  ASSERT_FALSE(server.ok());
  EXPECT_EQ(server.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(server.status().message().find("--tls-client-ca"), std::string::npos)
      << server.status().ToString();

  ModelRegistry registry2;
  ASSERT_TRUE(registry2.Add("small", SmallSynthesizer()).ok());
  Options not_pem = MutualTlsOptions();
  not_pem.tls_client_ca_path = Pki().WriteFile("not-a-ca.txt", "hello\n").string();
  auto bad = Server::BuildAndStart(not_pem, std::move(registry2));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("not-a-ca.txt holds no PEM block"), std::string::npos)
      << bad.status().ToString();
}

TEST(ClientTls, InconsistentTlsOptionsAreRefusedByConnect) {
  ASSERT_EQ(Pki().error(), "");
  client::ClientOptions token_in_plaintext;
  token_in_plaintext.bearer_token = "0123456789abcdef0123";
  auto a = client::Client::Connect("127.0.0.1:1", token_in_plaintext);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), client::Code::kInvalidArgument);
  EXPECT_NE(a.status().message().find("plaintext"), std::string::npos) << a.status().ToString();
  EXPECT_EQ(a.status().message().find("0123456789abcdef0123"), std::string::npos);

  client::ClientOptions cert_without_key;
  cert_without_key.use_tls = true;
  cert_without_key.tls_client_cert_pem = Pki().CertPem("client");
  auto b = client::Client::Connect("127.0.0.1:1", cert_without_key);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), client::Code::kInvalidArgument);

  client::ClientOptions roots_without_tls;
  roots_without_tls.tls_root_certs_pem = Pki().CertPem("server-ca");
  EXPECT_EQ(client::Client::Connect("127.0.0.1:1", roots_without_tls).status().code(),
            client::Code::kInvalidArgument);
}

}  // namespace
}  // namespace lipcart::server
