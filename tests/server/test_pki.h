// A throwaway PKI made with the openssl CLI at test time (openssl is installed by
// deploy/install-deps.sh, so its absence is a failure, not a skip): three CAs and leaf
// certificates signed by them, two of them expired. Removed with the object.
//
//   server-ca:  server          (DNS:localhost, IP:127.0.0.1; valid from 1 h ago for 1 day)
//               expired-server  (same names; valid 2020-01-01..2020-01-02)
//   client-ca:  client, expired-client
//   other-ca:   other-client    (valid, but from a CA the server does not trust)
//
// Each NAME has NAME.pem (certificate) and NAME.key (private key) in dir().
#pragma once

#include <filesystem>
#include <string>

namespace lipcart::server::testing {

class TestPki {
 public:
  TestPki();
  ~TestPki();
  TestPki(const TestPki&) = delete;
  TestPki& operator=(const TestPki&) = delete;

  // Empty when every file was made; otherwise what went wrong (with openssl's output).
  const std::string& error() const { return error_; }
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path cert(const std::string& name) const { return dir_ / (name + ".pem"); }
  std::filesystem::path key(const std::string& name) const { return dir_ / (name + ".key"); }
  // The contents of cert(name) / key(name).
  std::string CertPem(const std::string& name) const;
  std::string KeyPem(const std::string& name) const;
  // Writes `text` to dir()/name with `mode`; returns the path.
  std::filesystem::path WriteFile(const std::string& name, const std::string& text,
                                  unsigned mode = 0600) const;

 private:
  std::filesystem::path dir_;
  std::string error_;
};

// The whole file, or "" when it cannot be read.
std::string ReadText(const std::filesystem::path& path);

}  // namespace lipcart::server::testing
