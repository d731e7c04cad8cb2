// libFuzzer: what a (possibly broken or hostile) USB device answers to the Maestro driver's poll.
// Input layout: byte 0 picks the model, then answers as [length byte][bytes...] in the order of
// poll_requests(). decode_poll() must decode or say why it cannot; never crash or read past an
// answer; a decoded status has one position per channel of the model.
#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/maestro/usb_requests.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pb::maestro;
  if (size < 1) return 0;
  const auto& all = models();
  const Model& m = all[data[0] % all.size()];
  std::vector<std::vector<std::uint8_t>> answers;
  std::size_t i = 1;
  while (i < size && answers.size() < 4) {
    const std::size_t want = data[i++];
    const std::size_t len = std::min(want, size - i);
    answers.emplace_back(data + i, data + i + len);
    i += len;
  }
  std::string why;
  auto status = decode_poll(m, answers, why);
  if (!status && why.empty()) __builtin_trap();  // a rejection must say why
  if (status && status->positions.size() != m.channels) __builtin_trap();
  return 0;
}
