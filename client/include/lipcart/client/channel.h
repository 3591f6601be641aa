// The gRPC channel a Client uses, for code that drives its own stubs over the same
// connection settings (the load tester): TLS roots, client certificate, server-name override
// and the bearer token, from ClientOptions. Unlike client.h this header exposes gRPC types.
#pragma once

#include <grpcpp/channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include <memory>
#include <string>

#include "lipcart/client/client.h"

namespace lipcart::client {

// Channel credentials for `options`: insecure, or TLS with the roots and optional client
// certificate, composed with call credentials that add the bearer token. INVALID_ARGUMENT
// for inconsistent options (a token, client certificate or server name without TLS; a
// certificate without its key).
Result<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFor(
    const ClientOptions& options);

// A channel to `target` with those credentials; `args` gets the receive limit and, when set,
// the TLS server-name override.
Result<std::shared_ptr<grpc::Channel>> CreateChannel(const std::string& target,
                                                     const ClientOptions& options,
                                                     grpc::ChannelArguments args = {});

}  // namespace lipcart::client
