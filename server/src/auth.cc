#include "lipcart/server/auth.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "lipcart/server/metrics.h"

namespace lipcart::server {

namespace {

constexpr std::string_view kExemptHealth = "/grpc.health.v1.Health/";
constexpr std::string_view kExemptReflection[] = {"/grpc.reflection.v1alpha.ServerReflection/",
                                                  "/grpc.reflection.v1.ServerReflection/"};

bool IsTokenChar(unsigned char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '.' || c == '_' || c == '~' || c == '+' || c == '/' || c == '=';
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

bool StartsWithCaseInsensitive(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i) {
    const char a = static_cast<char>(std::tolower(static_cast<unsigned char>(s[i])));
    if (a != prefix[i]) return false;
  }
  return true;
}

}  // namespace

Result<TokenSet> TokenSet::FromTokens(const std::vector<std::string>& tokens) {
  TokenSet set;
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (tokens[i].empty() || tokens[i].size() > kMaxTokenBytes) {
      return InvalidArgumentError("token " + std::to_string(i) + " is " +
                                  std::to_string(tokens[i].size()) + " bytes (must be 1.." +
                                  std::to_string(kMaxTokenBytes) + ")");
    }
    Padded p;
    std::memcpy(p.bytes.data(), tokens[i].data(), tokens[i].size());
    p.length = tokens[i].size();
    set.tokens_.push_back(p);
  }
  return set;
}

bool TokenSet::Contains(std::string_view presented) const {
  // A presented token longer than any accepted one cannot match; its length is the caller's.
  if (presented.size() > kMaxTokenBytes) return false;
  std::array<unsigned char, kMaxTokenBytes> candidate{};
  std::memcpy(candidate.data(), presented.data(), presented.size());
  unsigned matches = 0;
  for (const Padded& token : tokens_) {
    // Zero padding alone would let "abc" match "abc\0": the lengths go into the same
    // accumulator, so a differing length is one more differing bit, found in the same time.
    size_t diff = token.length ^ presented.size();
    for (size_t i = 0; i < kMaxTokenBytes; ++i) diff |= token.bytes[i] ^ candidate[i];
    // 1 when diff == 0, else 0, without a branch: diff | -diff has its top bit set unless
    // diff is 0.
    matches |= static_cast<unsigned>(((diff | (~diff + 1)) >> (sizeof(size_t) * 8 - 1)) ^ 1);
  }
  return matches != 0;
}

Result<TokenSet> ReadTokenFile(const std::string& path, std::vector<std::string>* warnings) {
  const std::string where = "--auth-tokens " + path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return InvalidArgumentError(where + ": cannot read the token file (" + std::strerror(errno) +
                                ")");
  }
  if (!S_ISREG(st.st_mode)) return InvalidArgumentError(where + ": not a regular file");
  // Anyone who can write the file can add a token: refuse. Readable by all leaks the tokens
  // to every local user; a mounted secret is often 0644, so that is only a warning.
  if (st.st_mode & S_IWOTH) {
    return InvalidArgumentError(where +
                                ": the token file is writable by every user (chmod o-w, "
                                "or better 600)");
  }
  if (st.st_mode & S_IWGRP) {
    return InvalidArgumentError(where +
                                ": the token file is writable by its group (chmod g-w, "
                                "or better 600)");
  }
  if ((st.st_mode & S_IROTH) && warnings != nullptr) {
    warnings->push_back(where + ": the token file is readable by every user (chmod 600)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return InvalidArgumentError(where + ": cannot read the token file");
  std::vector<std::string> tokens;
  std::map<std::string, int> first_line;  // token -> line, to name duplicates
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string_view t = Trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::string at = where + " line " + std::to_string(number) + ": ";
    for (size_t i = 0; i < t.size(); ++i) {
      if (!IsTokenChar(static_cast<unsigned char>(t[i]))) {
        return InvalidArgumentError(at + "character " + std::to_string(i + 1) +
                                    " is not a token character (A-Z a-z 0-9 - . _ ~ + / =; one "
                                    "token per line)");
      }
    }
    if (t.size() < kMinTokenBytes || t.size() > kMaxTokenBytes) {
      return InvalidArgumentError(at + "the token is " + std::to_string(t.size()) +
                                  " characters; tokens must be " + std::to_string(kMinTokenBytes) +
                                  ".." + std::to_string(kMaxTokenBytes) +
                                  " (e.g. openssl rand -hex 32)");
    }
    auto [it, inserted] = first_line.emplace(std::string(t), number);
    if (!inserted) {
      return InvalidArgumentError(at + "the same token as line " + std::to_string(it->second));
    }
    tokens.emplace_back(t);
  }
  if (in.bad()) return InvalidArgumentError(where + ": read error");
  if (tokens.empty()) {
    return InvalidArgumentError(where + ": no tokens (only blank or # lines; one token per line)");
  }
  return TokenSet::FromTokens(tokens);
}

BearerTokenProcessor::BearerTokenProcessor(TokenSet tokens, AuthExemptions exemptions,
                                           Metrics* metrics)
    : tokens_(std::make_shared<const TokenSet>(std::move(tokens))),
      exemptions_(exemptions),
      metrics_(metrics) {}

void BearerTokenProcessor::ReplaceTokens(TokenSet tokens) {
  auto next = std::make_shared<const TokenSet>(std::move(tokens));
  std::lock_guard lock(mu_);
  tokens_.swap(next);  // the old set is freed outside the lock, by `next`
}

std::shared_ptr<const TokenSet> BearerTokenProcessor::Tokens() const {
  std::lock_guard lock(mu_);
  return tokens_;
}

bool BearerTokenProcessor::Exempt(std::string_view path) const {
  if (exemptions_.health && path.substr(0, kExemptHealth.size()) == kExemptHealth) return true;
  if (exemptions_.reflection) {
    for (std::string_view prefix : kExemptReflection) {
      if (path.substr(0, prefix.size()) == prefix) return true;
    }
  }
  return false;
}

grpc::Status BearerTokenProcessor::Process(const InputMetadata& auth_metadata,
                                           grpc::AuthContext* /*context*/,
                                           OutputMetadata* consumed_auth_metadata,
                                           OutputMetadata* /*response_metadata*/) {
  // The server auth filter passes the call's initial metadata, :path included.
  auto path = auth_metadata.find(":path");
  if (path != auth_metadata.end() &&
      Exempt(std::string_view(path->second.data(), path->second.size()))) {
    return grpc::Status::OK;
  }
  const auto [first, last] = auth_metadata.equal_range("authorization");
  grpc::Status refused;
  if (first == last) {
    refused = grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                           "no bearer token: send 'authorization: Bearer <token>' metadata (the "
                           "server was started with --auth-tokens)");
  } else if (std::next(first) != last) {
    refused = grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                           "more than one authorization metadata entry");
  } else {
    const std::string_view value(first->second.data(), first->second.size());
    constexpr std::string_view kScheme = "bearer ";
    if (!StartsWithCaseInsensitive(value, kScheme)) {
      refused = grpc::Status(grpc::StatusCode::UNAUTHENTICATED,
                             "the authorization metadata is not 'Bearer <token>'");
    } else if (!Tokens()->Contains(Trim(value.substr(kScheme.size())))) {
      refused = grpc::Status(grpc::StatusCode::UNAUTHENTICATED, "invalid bearer token");
    } else {
      consumed_auth_metadata->emplace("authorization", std::string(value));
      return grpc::Status::OK;
    }
  }
  if (metrics_ != nullptr) metrics_->CallFinished(grpc::StatusCode::UNAUTHENTICATED);
  return refused;
}

}  // namespace lipcart::server
