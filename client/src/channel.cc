#include "lipcart/client/channel.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>

namespace lipcart::client {

namespace {

// Adds the token to every call's metadata. gRPC attaches call credentials only on a secure
// channel, which is also the only place a bearer token belongs.
class BearerTokenPlugin final : public grpc::MetadataCredentialsPlugin {
 public:
  explicit BearerTokenPlugin(std::string token) : value_("Bearer " + std::move(token)) {}
  bool IsBlocking() const override { return false; }
  const char* GetType() const override { return "lipcart-bearer"; }
  grpc::Status GetMetadata(grpc::string_ref /*service_url*/, grpc::string_ref /*method_name*/,
                           const grpc::AuthContext& /*channel_auth_context*/,
                           std::multimap<grpc::string, grpc::string>* metadata) override {
    metadata->emplace("authorization", value_);
    return grpc::Status::OK;
  }

 private:
  std::string value_;
};

}  // namespace

Result<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFor(
    const ClientOptions& options) {
  if (!options.use_tls) {
    if (!options.bearer_token.empty()) {
      return Status(Code::kInvalidArgument,
                    "a bearer token needs TLS (use_tls / --tls or --tls-ca): it would be sent "
                    "in plaintext");
    }
    if (!options.tls_client_cert_pem.empty() || !options.tls_client_key_pem.empty() ||
        !options.tls_server_name.empty() || !options.tls_root_certs_pem.empty()) {
      return Status(Code::kInvalidArgument,
                    "TLS roots, a client certificate or a server name need use_tls");
    }
    return grpc::InsecureChannelCredentials();
  }
  if (options.tls_client_cert_pem.empty() != options.tls_client_key_pem.empty()) {
    return Status(Code::kInvalidArgument,
                  "a TLS client certificate needs its private key, and a key its certificate");
  }
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = options.tls_root_certs_pem;
  ssl.pem_cert_chain = options.tls_client_cert_pem;
  ssl.pem_private_key = options.tls_client_key_pem;
  std::shared_ptr<grpc::ChannelCredentials> creds = grpc::SslCredentials(ssl);
  if (!options.bearer_token.empty()) {
    for (char c : options.bearer_token) {
      // Metadata values must be printable ASCII; a newline would end the header.
      if (c < 0x21 || c > 0x7e) {
        return Status(Code::kInvalidArgument,
                      "the bearer token has a space or non-printable character");
      }
    }
    creds = grpc::CompositeChannelCredentials(
        creds, grpc::MetadataCredentialsFromPlugin(
                   std::make_unique<BearerTokenPlugin>(options.bearer_token)));
  }
  return creds;
}

Result<std::shared_ptr<grpc::Channel>> CreateChannel(const std::string& target,
                                                     const ClientOptions& options,
                                                     grpc::ChannelArguments args) {
  auto creds = ChannelCredentialsFor(options);
  if (!creds.ok()) return creds.status();
  args.SetMaxReceiveMessageSize(options.max_receive_message_bytes);
  if (!options.tls_server_name.empty()) args.SetSslTargetNameOverride(options.tls_server_name);
  return grpc::CreateCustomChannel(target, *creds, args);
}

}  // namespace lipcart::client
