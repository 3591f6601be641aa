// A minimal HTTP/1.0 GET over a loopback socket, for scraping /metrics in tests.
#pragma once

#include <string>

namespace lipcart::server::testing {

// GET http://127.0.0.1:port/path (the server closes after the reply); the body, or "" on any
// failure. Every socket operation times out after 2 s.
std::string HttpGet(int port, const std::string& path);

// The value of one Prometheus series (name plus labels exactly as exposed), NaN when absent.
double PrometheusSample(const std::string& text, const std::string& series);

}  // namespace lipcart::server::testing
