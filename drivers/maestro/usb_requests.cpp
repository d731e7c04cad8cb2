#include "drivers/maestro/usb_requests.hpp"
#include "core/diag/plural.hpp"

namespace pb::maestro {

const std::vector<Model>& models() {
  static const std::vector<Model> all = {{"micro6", "Micro Maestro 6", 0x0089, 6},
                                         {"mini12", "Mini Maestro 12", 0x008a, 12},
                                         {"mini18", "Mini Maestro 18", 0x008b, 18},
                                         {"mini24", "Mini Maestro 24", 0x008c, 24}};
  return all;
}

const Model* model_by_name(std::string_view name) {
  for (const auto& m : models())
    if (name == m.name) return &m;
  return nullptr;
}

const Model* model_by_product_id(std::uint16_t pid) {
  for (const auto& m : models())
    if (pid == m.product_id) return &m;
  return nullptr;
}

ControlRequest set_target_request(std::uint8_t channel, std::uint16_t target) {
  return {kVendorOut, kRequestSetTarget, target, channel, 0};
}
ControlRequest set_speed_request(std::uint8_t channel, std::uint16_t speed) {
  return {kVendorOut, kRequestSetServoVariable, speed, channel, 0};
}
ControlRequest set_acceleration_request(std::uint8_t channel, std::uint16_t accel) {
  return {kVendorOut, kRequestSetServoVariable, accel, static_cast<std::uint16_t>(channel | 0x80), 0};
}
ControlRequest clear_errors_request() { return {kVendorOut, kRequestClearErrors, 0, 0, 0}; }

std::vector<ControlRequest> poll_requests(const Model& m) {
  const auto servos = static_cast<std::uint16_t>(m.channels * kServoStatusSize);
  if (m.channels == 6) return {{kVendorIn, kRequestGetVariables, 0, 0, static_cast<std::uint16_t>(kMicroVariablesSize + servos)}};
  return {{kVendorIn, kRequestGetVariables, 0, 0, static_cast<std::uint16_t>(kMiniVariablesSize)},
          {kVendorIn, kRequestGetServoSettings, 0, 0, servos}};
}

namespace {
std::uint16_t u16(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
}  // namespace

std::optional<DeviceStatus> decode_poll(const Model& m, const std::vector<std::vector<std::uint8_t>>& answers,
                                        std::string& why) {
  const auto wanted = poll_requests(m);
  if (answers.size() != wanted.size()) {
    why = "expected " + std::to_string(wanted.size()) + " answers, got " + std::to_string(answers.size());
    return std::nullopt;
  }
  for (std::size_t i = 0; i < wanted.size(); ++i)
    if (answers[i].size() < wanted[i].length) {
      why = "short answer to request 0x" + std::string(wanted[i].request == kRequestGetVariables ? "83" : "87") + ": " +
            std::to_string(answers[i].size()) + " of " + count_of(wanted[i].length, "byte");
      return std::nullopt;
    }
  DeviceStatus s;
  s.errors = u16(answers[0], 2);
  const auto& servo_bytes = answers.back();
  const std::size_t base = m.channels == 6 ? kMicroVariablesSize : 0;
  for (unsigned c = 0; c < m.channels; ++c) s.positions.push_back(u16(servo_bytes, base + c * kServoStatusSize));
  return s;
}

}  // namespace pb::maestro
