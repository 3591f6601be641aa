#include "connection_flags.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lipcart::client::cli {

namespace {

Result<std::string> ReadPem(const std::string& flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(Code::kNotFound, flag + " " + path + ": cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (ss.str().find("-----BEGIN ") == std::string::npos) {
    return Status(Code::kInvalidArgument,
                  flag + " " + path + ": no PEM block (-----BEGIN ...) in the file");
  }
  return ss.str();
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

void AddConnectionFlags(CLI::App* cmd, ConnectionFlags* flags, const std::string& server_help) {
  const std::string group = "Connection";
  cmd->add_option("--server", flags->server, server_help)->capture_default_str()->group(group);
  cmd->add_flag("--tls", flags->tls, "Connect with TLS (the system roots unless --tls-ca)")
      ->envname("LIPCART_CLIENT_TLS")
      ->group(group);
  cmd->add_option("--tls-ca", flags->tls_ca, "PEM roots for the server's certificate (TLS)")
      ->envname("LIPCART_CLIENT_TLS_CA")
      ->group(group);
  cmd->add_option("--tls-cert", flags->tls_cert, "PEM client certificate (mutual TLS)")
      ->envname("LIPCART_CLIENT_TLS_CERT")
      ->group(group);
  cmd->add_option("--tls-key", flags->tls_key, "PEM private key of --tls-cert")
      ->envname("LIPCART_CLIENT_TLS_KEY")
      ->group(group);
  cmd->add_option("--tls-server-name", flags->tls_server_name,
                  "Name the server's certificate must carry (default: the host of --server)")
      ->envname("LIPCART_CLIENT_TLS_SERVER_NAME")
      ->group(group);
  cmd->add_option("--token-file", flags->token_file,
                  "File with the bearer token (else $LIPCART_TOKEN); needs TLS")
      ->envname("LIPCART_TOKEN_FILE")
      ->group(group);
}

Result<std::string> ReadClientToken(const std::string& path) {
  const std::string where = "--token-file " + path;
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(Code::kNotFound, where + ": cannot read the file");
  std::string line, token;
  int number = 0, token_line = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = Trim(line);
    if (t.empty() || t.front() == '#') continue;
    if (token_line != 0) {
      return Status(Code::kInvalidArgument,
                    where + " line " + std::to_string(number) + ": a second token (line " +
                        std::to_string(token_line) + " has one); the client sends exactly one");
    }
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] < 0x21 || t[i] > 0x7e) {
        return Status(Code::kInvalidArgument, where + " line " + std::to_string(number) +
                                                  ": character " + std::to_string(i + 1) +
                                                  " is a space or not printable ASCII");
      }
    }
    token = t;
    token_line = number;
  }
  if (token.empty()) {
    return Status(Code::kInvalidArgument, where + ": no token (only blank or # lines)");
  }
  return token;
}

Result<ClientOptions> MakeClientOptions(const ConnectionFlags& flags, ClientOptions base) {
  base.use_tls = flags.tls || !flags.tls_ca.empty() || !flags.tls_cert.empty() ||
                 !flags.tls_key.empty() || !flags.tls_server_name.empty();
  if (flags.tls_cert.empty() != flags.tls_key.empty()) {
    return Status(Code::kInvalidArgument, "--tls-cert and --tls-key go together (mutual TLS)");
  }
  if (!flags.tls_ca.empty()) {
    auto pem = ReadPem("--tls-ca", flags.tls_ca);
    if (!pem.ok()) return pem.status();
    base.tls_root_certs_pem = std::move(pem).value();
  }
  if (!flags.tls_cert.empty()) {
    auto cert = ReadPem("--tls-cert", flags.tls_cert);
    if (!cert.ok()) return cert.status();
    auto key = ReadPem("--tls-key", flags.tls_key);
    if (!key.ok()) return key.status();
    base.tls_client_cert_pem = std::move(cert).value();
    base.tls_client_key_pem = std::move(key).value();
  }
  base.tls_server_name = flags.tls_server_name;
  std::string token_source;
  if (!flags.token_file.empty()) {
    auto token = ReadClientToken(flags.token_file);
    if (!token.ok()) return token.status();
    base.bearer_token = std::move(token).value();
    token_source = "--token-file";
  } else if (const char* env = std::getenv("LIPCART_TOKEN"); env != nullptr && *env != '\0') {
    base.bearer_token = Trim(env);
    token_source = "LIPCART_TOKEN";
  }
  if (!base.bearer_token.empty() && !base.use_tls) {
    return Status(Code::kInvalidArgument,
                  token_source +
                      " gives a bearer token but the connection is plaintext, where anyone on "
                      "the path can read it: add --tls or --tls-ca FILE");
  }
  return base;
}

Result<Client> Connect(const ConnectionFlags& flags, ClientOptions base) {
  auto options = MakeClientOptions(flags, std::move(base));
  if (!options.ok()) return options.status();
  return Client::Connect(flags.server, std::move(options).value());
}

}  // namespace lipcart::client::cli
