#include "drivers/hid/hid_enumeration.hpp"

#include "drivers/hid/channel_listing.hpp"

#include <hidapi/hidapi.h>
#include <unistd.h>

#include <algorithm>
#include <cwchar>

#include "drivers/hid/channel_table.hpp"
#include "drivers/hid/hidraw_node.hpp"
#include "drivers/hid/report_descriptor.hpp"

namespace pb::hid {

namespace {

std::string utf8(const wchar_t* w) {
  std::string s;
  if (!w) return s;
  for (; *w; ++w) {
    auto c = std::uint32_t(*w);
    if (c < 0x80) {
      s += char(c);
    } else if (c < 0x800) {
      s += char(0xc0 | (c >> 6)), s += char(0x80 | (c & 0x3f));
    } else if (c < 0x10000) {
      s += char(0xe0 | (c >> 12)), s += char(0x80 | ((c >> 6) & 0x3f)), s += char(0x80 | (c & 0x3f));
    } else {
      s += char(0xf0 | (c >> 18)), s += char(0x80 | ((c >> 12) & 0x3f)), s += char(0x80 | ((c >> 6) & 0x3f)),
          s += char(0x80 | (c & 0x3f));
    }
  }
  return s;
}

}  // namespace

std::vector<HidDeviceInfo> enumerate_hid() {
  static const bool initialised = hid_init() == 0;
  std::vector<HidDeviceInfo> out;
  if (!initialised) return out;
  hid_device_info* all = hid_enumerate(0, 0);
  for (hid_device_info* d = all; d; d = d->next) {
    HidDeviceInfo i;
    i.path = d->path ? d->path : "";
    i.vid = d->vendor_id;
    i.pid = d->product_id;
    i.serial = utf8(d->serial_number);
    i.manufacturer = utf8(d->manufacturer_string);
    i.name = utf8(d->product_string);
    i.usage_page = d->usage_page;
    i.usage = d->usage;
    i.interface = d->interface_number;
    out.push_back(std::move(i));
  }
  hid_free_enumeration(all);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  return out;
}

bool matches(const HidMatch& m, const HidDeviceInfo& d) {
  return (!m.vid || *m.vid == d.vid) && (!m.pid || *m.pid == d.pid) && (!m.serial || *m.serial == d.serial) &&
         (!m.usage_page || *m.usage_page == d.usage_page) && (!m.usage || *m.usage == d.usage) &&
         (!m.interface || *m.interface == d.interface) && (!m.path || *m.path == d.path);
}

std::vector<drivers::ChannelInfo> channel_infos(const std::vector<std::uint8_t>& descriptor, std::string& error) {
  std::vector<drivers::ChannelInfo> out;
  auto parsed = parse_report_descriptor(descriptor);
  if (!parsed.descriptor) {
    error = parsed.error;
    return out;
  }
  for (const auto& c : build_channels(*parsed.descriptor))
    out.push_back({c.name, c.is_input() ? drivers::Direction::input : drivers::Direction::output,
                   c.detail(*parsed.descriptor)});
  return out;
}

std::vector<HidDeviceInfo> list_hid_devices() {
  std::vector<HidDeviceInfo> out;
  for (auto& d : enumerate_hid()) {
    if (!out.empty() && out.back().path == d.path) continue;  // a second top-level collection
    std::string error;
    int fd = open_hidraw(d.path, error);
    if (fd >= 0) {
      HidrawInfo info;
      if (read_hidraw_info(fd, info, error)) {
        if (d.name.empty()) d.name = info.name;
        d.channels = channel_infos(info.descriptor, error);
        if (auto parsed = parse_report_descriptor(info.descriptor); parsed.descriptor)
          d.channel_lines = channel_listing(*parsed.descriptor);
      }
      ::close(fd);
    }
    d.error = error;
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace pb::hid
