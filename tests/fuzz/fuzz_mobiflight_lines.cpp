// libFuzzer: bytes from a MobiFlight board (or anything on its port) through the CmdMessenger
// decoder, the event parser and the config-text parser. Must never crash, hang or read out of
// bounds, whatever comes.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "drivers/mobiflight/board_config.hpp"
#include "drivers/mobiflight/cmd_messenger.hpp"
#include "drivers/mobiflight/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pb::mobiflight;
  Decoder d(256);
  std::string why;
  auto on_message = [&](const Message& m) {
    auto e = parse_event(m, &why);
    if (!e) return;
    if (auto* info = std::get_if<InfoEvent>(&*e)) {
      (void)board_info(*info);
      if (info->args.size() == 1) {
        auto c = parse_board_config(info->args[0], &why);
        if (c) {
          (void)c->text();
          (void)c->summary();
          (void)config_chunks(*c, 91);
        }
      }
    }
  };
  // Fed twice: whole, then in two pieces (framing across reads).
  d.feed(std::span(data, size), on_message);
  d.reset();
  d.feed(std::span(data, size / 2), on_message);
  d.feed(std::span(data + size / 2, size - size / 2), on_message);
  (void)parse_board_config(std::string(reinterpret_cast<const char*>(data), size), &why);
  return 0;
}
