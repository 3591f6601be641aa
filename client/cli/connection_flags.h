// The connection flags every lipcart-client subcommand that talks to a server shares:
// address, TLS (roots, client certificate for mutual TLS, server-name override) and the
// bearer token. One place, so every command takes the same flags and environment variables.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "lipcart/client/client.h"

namespace lipcart::client::cli {

struct ConnectionFlags {
  std::string server = "127.0.0.1:50051";
  bool tls = false;             // TLS with the system roots (any --tls-* flag implies it)
  std::string tls_ca;           // PEM roots the server's certificate must chain to
  std::string tls_cert;         // PEM client certificate chain (mutual TLS)
  std::string tls_key;          // its PEM private key
  std::string tls_server_name;  // name the server certificate must carry (default: the host)
  std::string token_file;       // one bearer token; else $LIPCART_TOKEN
};

// Adds --server, --tls, --tls-ca, --tls-cert, --tls-key, --tls-server-name and --token-file
// (env LIPCART_CLIENT_TLS, LIPCART_CLIENT_TLS_CA, LIPCART_CLIENT_TLS_CERT,
// LIPCART_CLIENT_TLS_KEY, LIPCART_CLIENT_TLS_SERVER_NAME, LIPCART_TOKEN_FILE) to `cmd`, in a
// "Connection" group. The flags write into `*flags`, which must outlive parsing.
void AddConnectionFlags(CLI::App* cmd, ConnectionFlags* flags,
                        const std::string& server_help = "Server address");

// The bearer token of a token file: the one line that is not blank or a # comment, trimmed.
// INVALID_ARGUMENT (with the file and line) for none, two, or a character that cannot go in
// a header; NOT_FOUND for an unreadable file.
Result<std::string> ReadClientToken(const std::string& path);

// Reads the PEM files and the token (--token-file, else the LIPCART_TOKEN environment
// variable) into `base`. Errors name the flag and file; a token without TLS is refused.
Result<ClientOptions> MakeClientOptions(const ConnectionFlags& flags, ClientOptions base = {});

// MakeClientOptions, then Client::Connect(flags.server, ...).
Result<Client> Connect(const ConnectionFlags& flags, ClientOptions base = {});

}  // namespace lipcart::client::cli
