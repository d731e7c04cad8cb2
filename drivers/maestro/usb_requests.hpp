#pragma once
// The Maestro's native USB interface: vendor control transfers on endpoint 0 (pure: the
// requests as values, and the decoding of what the device answers). Source: Pololu's
// pololu-usb-sdk, Maestro/Usc/Usc_protocol.cs (enum uscRequest, ServoStatus, MicroMaestroVariables,
// MiniMaestroVariables) and Maestro/Usc/Usc.cs (vendorID, productIDArray, setTarget, setSpeed,
// setAcceleration, getVariablesMicroMaestro, getVariablesMiniMaestro, clearErrors).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pb::maestro {

// Usc.cs: vendorID = 0x1ffb; productIDArray = { 0x0089, 0x008a, 0x008b, 0x008c }, servoCount
// 6, 12, 18, 24 by product id.
inline constexpr std::uint16_t kVendorId = 0x1ffb;

struct Model {
  const char* name;       // the `model:` key's value, e.g. "mini12"
  const char* product;    // "Micro Maestro 6"
  std::uint16_t product_id;
  unsigned channels;
};
const std::vector<Model>& models();
const Model* model_by_name(std::string_view name);
const Model* model_by_product_id(std::uint16_t pid);

// Usc_protocol.cs enum uscRequest.
inline constexpr std::uint8_t kRequestGetVariables = 0x83;
inline constexpr std::uint8_t kRequestSetServoVariable = 0x84;  // speed; acceleration with wIndex | 0x80
inline constexpr std::uint8_t kRequestSetTarget = 0x85;
inline constexpr std::uint8_t kRequestClearErrors = 0x86;
inline constexpr std::uint8_t kRequestGetServoSettings = 0x87;  // Mini Maestro only

// Usc.cs: controlTransfer(0x40, ...) for requests without data to read, (0xC0, ...) to read:
// vendor type, device recipient, OUT / IN.
inline constexpr std::uint8_t kVendorOut = 0x40;
inline constexpr std::uint8_t kVendorIn = 0xC0;

struct ControlRequest {
  std::uint8_t request_type = kVendorOut;
  std::uint8_t request = 0;
  std::uint16_t value = 0;
  std::uint16_t index = 0;
  std::uint16_t length = 0;  // IN: bytes expected
  bool operator==(const ControlRequest&) const = default;
};

// Usc.setTarget: (0x40, REQUEST_SET_TARGET, value = target, index = servo).
ControlRequest set_target_request(std::uint8_t channel, std::uint16_t target);
// Usc.setSpeed: (0x40, REQUEST_SET_SERVO_VARIABLE, value = speed, index = servo).
ControlRequest set_speed_request(std::uint8_t channel, std::uint16_t speed);
// Usc.setAcceleration: "set the high bit of servo to specify acceleration": index = servo | 0x80.
ControlRequest set_acceleration_request(std::uint8_t channel, std::uint16_t accel);
// Usc.clearErrors: (0x40, REQUEST_CLEAR_ERRORS, 0, 0). GET_VARIABLES does not clear the error
// register (the serial Get Errors does), so the driver clears after reading a non-zero one.
ControlRequest clear_errors_request();

// ServoStatus (Pack = 1): u16 position, u16 target, u16 speed, u8 acceleration = 7 bytes.
inline constexpr std::size_t kServoStatusSize = 7;
// MicroMaestroVariables (Pack = 1): stackPointer u8, callStackPointer u8, errors u16,
// programCounter u16, buffer s16[3], stack s16[32], callStack u16[10], scriptDone u8,
// buffer2 u8 = 98 bytes, then servoCount ServoStatus. (protocol.h's comment says 139 in all; the
// C# layout it is read with gives 98 + 6 x 7 = 140.)
inline constexpr std::size_t kMicroVariablesSize = 98;
// MiniMaestroVariables (Pack = 1): the same first 6 bytes, scriptDone u8, performanceFlags u8.
inline constexpr std::size_t kMiniVariablesSize = 8;

// What one poll reads: on the Micro Maestro one GET_VARIABLES carries errors and channels; on a
// Mini Maestro GET_VARIABLES (errors) and GET_SERVO_SETTINGS (channels).
std::vector<ControlRequest> poll_requests(const Model& m);

struct DeviceStatus {
  std::uint16_t errors = 0;
  std::vector<std::uint16_t> positions;  // quarter-us, one per channel of the model
};
// Decodes the answers to poll_requests(m), in the same order. nullopt and `why` on a short or
// missing answer.
std::optional<DeviceStatus> decode_poll(const Model& m, const std::vector<std::vector<std::uint8_t>>& answers,
                                        std::string& why);

}  // namespace pb::maestro
