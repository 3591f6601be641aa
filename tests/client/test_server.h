// A baseline server on a free loopback port for the length of one test.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "baseline_service.h"
#include "lipcart/client/client.h"

namespace lipcart::client {

// "hello" as 5 phones ending at 1.0 s: floor(1.0 * 60000/1001) + 1 = 60 frames.
inline std::vector<TimedPhone> HelloPhones() {
  return {{"sil", 0, 2'000'000},
          {"hh", 2'000'000, 3'000'000},
          {"ah", 3'000'000, 5'000'000},
          {"l", 5'000'000, 7'000'000},
          {"ow", 7'000'000, 10'000'000}};
}

class BaselineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    server_ = BaselineServer::Start({}, &error);
    ASSERT_NE(server_, nullptr) << error;
    auto c = Client::Connect(server_->address());
    ASSERT_TRUE(c.ok()) << c.status().ToString();
    client_ = std::make_unique<Client>(std::move(c).value());
  }
  std::unique_ptr<BaselineServer> server_;
  std::unique_ptr<Client> client_;
};

}  // namespace lipcart::client
