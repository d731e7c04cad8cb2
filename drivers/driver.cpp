#include "drivers/driver.hpp"

namespace pb::drivers {

const char* to_string(DeviceState s) {
  switch (s) {
    case DeviceState::offline: return "offline";
    case DeviceState::online: return "online";
    case DeviceState::degraded: return "degraded";
  }
  return "unknown";
}

}  // namespace pb::drivers
