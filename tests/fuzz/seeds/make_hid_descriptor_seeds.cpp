// Writes tests/fuzz/seeds/hid_descriptor/* from the unit tests' real descriptors, in the layout
// fuzz_hid_descriptor.cpp reads: a 2-byte little-endian length, the descriptor, then report
// slices whose first byte b gives the slice's length b*4+1. Not built by CMake; run from the
// repository root after changing tests/drivers/hid/real_descriptors.hpp:
//   g++ -std=c++20 -I. tests/fuzz/seeds/make_hid_descriptor_seeds.cpp -o /tmp/gen
//   (cd tests/fuzz/seeds/hid_descriptor && /tmp/gen)
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>
#include "tests/drivers/hid/real_descriptors.hpp"
using namespace pb::hid::testdata;
static void put(const std::string& name, const std::vector<std::uint8_t>& d) {
  std::vector<std::uint8_t> out{std::uint8_t(d.size() & 0xff), std::uint8_t(d.size() >> 8)};
  out.insert(out.end(), d.begin(), d.end());
  // Three report slices: 13 bytes (report id 1, then a ramp), 29 bytes (id 3), 9 bytes of 0xff.
  std::uint8_t s1[13] = {3, 1, 0x10, 0x20, 0x40, 0x80, 0x7f, 0x01, 0x02, 0x04, 0x08, 0x00, 0xff};
  out.insert(out.end(), s1, s1 + 13);
  std::vector<std::uint8_t> s2(29, 0x55);
  s2[0] = 7; s2[1] = 3;
  out.insert(out.end(), s2.begin(), s2.end());
  std::vector<std::uint8_t> s3(9, 0xff);
  s3[0] = 2;
  out.insert(out.end(), s3.begin(), s3.end());
  std::ofstream(name, std::ios::binary).write(reinterpret_cast<const char*>(out.data()), out.size());
}
int main() {
  put("saitek_gamepad", saitek_gamepad);
  put("asus_gamepad", asus_gamepad);
  put("arduino_joystick_library", arduino_joystick_library);
  put("xbox_elite2", xbox_elite2);
  put("boot_keyboard", boot_keyboard);
  put("diy_button_box", diy_button_box);
}
