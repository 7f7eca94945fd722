// MakeBus: dispatch to the backends compiled into this build.
#include <stdexcept>
#include <string>

#include "idl/backends.h"
#include "idl/bus.h"

namespace datri::bus {

bool BackendAvailable(Backend backend) {
  switch (backend) {
    case Backend::kFastDds:
#ifdef DATRI_BUS_HAVE_FASTDDS
      return true;
#else
      return false;
#endif
    case Backend::kCycloneDds:
#ifdef DATRI_BUS_HAVE_CYCLONEDDS
      return true;
#else
      return false;
#endif
    case Backend::kInproc: return true;
  }
  return false;
}

namespace {
std::unique_ptr<Bus> Configured(std::unique_ptr<Bus> bus, const BusOptions& options) {
  bus->SetReliableAll(options.reliable_all);
  return bus;
}
}  // namespace

std::unique_ptr<Bus> MakeBus(const BusOptions& options) {
  if (options.domain_id > 232) {
    throw std::runtime_error("datri bus: domain_id " + std::to_string(options.domain_id) +
                             " out of range 0..232");
  }
  if (options.security.enabled && options.backend == Backend::kInproc) {
    throw std::runtime_error("datri bus: inproc has no DDS Security (it never leaves the "
                             "process); turn security off or use fastdds or cyclonedds");
  }
  switch (options.backend) {
    case Backend::kFastDds:
#ifdef DATRI_BUS_HAVE_FASTDDS
      return Configured(MakeFastDdsBus(options), options);
#else
      break;
#endif
    case Backend::kCycloneDds:
#ifdef DATRI_BUS_HAVE_CYCLONEDDS
      return Configured(MakeCycloneDdsBus(options), options);
#else
      break;
#endif
    case Backend::kInproc: return Configured(MakeInprocBus(options), options);
  }
  throw std::runtime_error("datri bus: backend '" + std::string(BackendName(options.backend)) +
                           "' was not built (configure with DATRI_WITH_FASTDDS=ON / "
                           "DATRI_WITH_CYCLONEDDS=ON)");
}

}  // namespace datri::bus
