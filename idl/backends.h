// Factories of the bus backends (internal to idl/; nodes use MakeBus()).
#pragma once

#include <memory>

#include "idl/bus.h"

namespace datri::bus {

std::unique_ptr<Bus> MakeFastDdsBus(const BusOptions& options);     // idl/fastdds
std::unique_ptr<Bus> MakeCycloneDdsBus(const BusOptions& options);  // idl/cyclonedds
std::unique_ptr<Bus> MakeInprocBus(const BusOptions& options);      // idl/inproc

}  // namespace datri::bus
