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
    BusOptions options;
    options.backend = ParseBackend(argv[2]);
    options.domain_id = static_cast<uint32_t>(std::stoul(argv[3]));
    auto bus = MakeBus(options);
    return RunAllTopicsPeer(*bus, argv[1], std::stol(argv[4]),
                            "peer (" + std::string(argv[2]) + ")");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer: %s\n", e.what());
    return 3;
  }
}
