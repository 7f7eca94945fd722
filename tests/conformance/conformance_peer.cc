// Helper process of the cross-process conformance test.
//   datri_conformance_peer pub <backend> <domain> <timeout_ms>   publish every topic's sample
//                                                                 until killed or timeout
//   datri_conformance_peer sub <backend> <domain> <timeout_ms>   exit 0 once every topic's
//                                                                 sample arrived intact, 1 on timeout
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include "tests/conformance/all_topics.h"

int main(int argc, char** argv) {
  using namespace datri::bus;
  using namespace datri::bus::testing;
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s pub|sub <backend> <domain> <timeout_ms>\n", argv[0]);
    return 2;
  }
  try {
    const std::string role = argv[1];
    BusOptions options;
    options.backend = ParseBackend(argv[2]);
    options.domain_id = static_cast<uint32_t>(std::stoul(argv[3]));
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(std::stol(argv[4]));
    auto bus = MakeBus(options);
    if (role == "pub") {
      AllTopicsPublisher pub(*bus);
      while (std::chrono::steady_clock::now() < deadline) {
        pub.PublishAll();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      return 0;
    }
    if (role == "sub") {
      AllTopicsSubscriber sub(*bus);
      while (std::chrono::steady_clock::now() < deadline) {
        if (sub.Poll()) return 0;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::fprintf(stderr, "peer (%s): missing:%s\n", argv[2], sub.Missing().c_str());
      return 1;
    }
    std::fprintf(stderr, "unknown role '%s'\n", role.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer: %s\n", e.what());
    return 3;
  }
}
