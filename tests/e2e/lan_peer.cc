// Network peer of the end-to-end tests: like the conformance peer, but the bus comes from the
// environment (DATRI_DDS, DATRI_DDS_DOMAIN, DATRI_DDS_INTERFACE, DATRI_DDS_PEERS,
// DATRI_DDS_PROFILE), so that it can run inside a network namespace on a given interface or with
// a vendor profile file.
//   datri_lan_peer pub <timeout_ms>   publish every topic's sample until killed or timeout
//   datri_lan_peer sub <timeout_ms>   exit 0 once every topic's sample arrived intact, 1 on timeout
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>

#include "tests/conformance/all_topics.h"

int main(int argc, char** argv) {
  using namespace datri::bus;
  using namespace datri::bus::testing;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s pub|sub <timeout_ms>  (bus from DATRI_DDS* variables)\n",
                 argv[0]);
    return 2;
  }
  try {
    const BusOptions options = BusOptionsFromEnv();
    auto bus = MakeBus(options);
    return RunAllTopicsPeer(*bus, argv[1], std::stol(argv[2]),
                            "lan peer (" + std::string(BackendName(options.backend)) + ")");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lan peer: %s\n", e.what());
    return 3;
  }
}
