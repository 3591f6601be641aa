// TLS: a self-signed localhost certificate made with the openssl CLI at test time (openssl is
// installed by deploy/install-deps.sh, so its absence is a failure, not a skip).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_server.h"

namespace lipcart::server {
namespace {

using testing::HelloWorld;
using testing::SmallSynthesizer;
using testing::StartTestServer;
using testing::ToClientPhones;
namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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

}  // namespace
}  // namespace lipcart::server
