// Bearer-token authentication for lipcart-server: the token file, a constant-time token set,
// and the gRPC AuthMetadataProcessor that checks `authorization: Bearer <token>` on every
// call (the Animator's callback methods, health and reflection alike) before any handler runs.
//
// gRPC 1.51 runs an AuthMetadataProcessor only on TLS credentials (its insecure server
// credentials abort in SetAuthMetadataProcessor), and a bearer token sent in plaintext can be read
// off the wire, so tokens need TLS: Options with auth_tokens_path and no certificate fail at start.
#pragma once

#include <grpcpp/security/auth_metadata_processor.h>

#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "lipcart/status.h"

namespace lipcart::server {

class Metrics;

// Longest token accepted, bytes. Every comparison runs over this many bytes, whatever the
// lengths, so its time says nothing about the tokens.
inline constexpr size_t kMaxTokenBytes = 512;
// Shortest token accepted in a token file, bytes: a short token is a guessable one.
inline constexpr size_t kMinTokenBytes = 16;

// The accepted tokens, each zero-padded to kMaxTokenBytes.
class TokenSet {
 public:
  // Tokens must be 1..kMaxTokenBytes bytes (the file reader enforces more).
  static Result<TokenSet> FromTokens(const std::vector<std::string>& tokens);

  // True when `presented` equals one of the tokens. Constant time in the tokens: every token
  // is compared over all kMaxTokenBytes bytes, with no exit on the first differing byte and
  // no stop at the first match, and the lengths are folded into the same accumulator. Only
  // `presented`'s own length (the caller's, not a secret) decides the one early exit, for
  // presented tokens longer than any accepted token can be.
  bool Contains(std::string_view presented) const;
  size_t size() const { return tokens_.size(); }

 private:
  struct Padded {
    std::array<unsigned char, kMaxTokenBytes> bytes{};
    size_t length = 0;
  };
  std::vector<Padded> tokens_;
};

// Reads a token file: one token per line; blank lines and lines starting with '#' (after
// leading spaces) are ignored; spaces around a token are trimmed. Tokens are
// kMinTokenBytes..kMaxTokenBytes of RFC 6750 token characters (A-Z a-z 0-9 - . _ ~ + / =).
// Errors name the file and line (never the token): unreadable, no tokens, a bad character,
// too short or long, a duplicate, or a file writable by its group or by every user. `warnings` gets
// a note when the file is readable by every user.
Result<TokenSet> ReadTokenFile(const std::string& path, std::vector<std::string>* warnings);

// The methods an exempt service's calls have: "/grpc.health.v1.Health/",
// "/grpc.reflection.v1alpha.ServerReflection/" (and v1).
struct AuthExemptions {
  bool health = false;
  bool reflection = false;
};

// Checks every call's bearer token. Missing, malformed or unknown -> UNAUTHENTICATED, with a
// message that never contains what was sent. The authorization entry is consumed, so
// handlers never see the token.
class BearerTokenProcessor final : public grpc::AuthMetadataProcessor {
 public:
  // `metrics` may be null; otherwise refused calls count as UNAUTHENTICATED there.
  BearerTokenProcessor(TokenSet tokens, AuthExemptions exemptions, Metrics* metrics);

  // The check is a few microseconds of arithmetic: run it inline on gRPC's thread.
  bool IsBlocking() const override { return false; }
  grpc::Status Process(const InputMetadata& auth_metadata, grpc::AuthContext* context,
                       OutputMetadata* consumed_auth_metadata,
                       OutputMetadata* response_metadata) override;

  // Whether a call to `path` ("/package.Service/Method") needs no token.
  bool Exempt(std::string_view path) const;

  // Swaps in a new set (token rotation without a restart): calls checked from now on use it;
  // a check already running finishes with the set it started with.
  void ReplaceTokens(TokenSet tokens);

 private:
  std::shared_ptr<const TokenSet> Tokens() const;

  mutable std::mutex mu_;  // guards tokens_ (the pointer; a set is never changed in place)
  std::shared_ptr<const TokenSet> tokens_;
  AuthExemptions exemptions_;
  Metrics* metrics_;
};

}  // namespace lipcart::server
