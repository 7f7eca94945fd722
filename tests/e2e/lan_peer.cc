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
    const std::string role = argv[1];
    const BusOptions options = BusOptionsFromEnv();
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(std::stol(argv[2]));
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
        if (sub.Poll()) {
          std::printf("lan peer (%s): all topics received\n",
                      std::string(BackendName(options.backend)).c_str());
          return 0;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::fprintf(stderr, "lan peer (%s): missing:%s\n",
                   std::string(BackendName(options.backend)).c_str(), sub.Missing().c_str());
      return 1;
    }
    std::fprintf(stderr, "unknown role '%s'\n", role.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lan peer: %s\n", e.what());
    return 3;
  }
}
