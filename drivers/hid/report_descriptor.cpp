#include "drivers/hid/report_descriptor.hpp"
#include "core/diag/plural.hpp"

#include <cstdio>
#include <map>
#include <utility>

namespace pb::hid {

const char* to_string(ReportType t) {
  switch (t) {
    case ReportType::input: return "input";
    case ReportType::output: return "output";
    case ReportType::feature: return "feature";
  }
  return "unknown";
}

std::uint32_t ReportItem::usage_count() const {
  std::uint64_t n = 0;
  for (const auto& r : usages) n += r.size();
  return n > 0xffffffffu ? 0xffffffffu : std::uint32_t(n);
}

std::optional<Usage> ReportItem::usage_at(std::uint32_t i) const {
  if (usages.empty()) return std::nullopt;
  for (const auto& r : usages) {
    if (i < r.size()) return r.first + i;
    i -= r.size();
  }
  if (is_variable()) return usages.back().last;  // the last usage applies to the rest
  return std::nullopt;
}

const ReportLayout* ReportDescriptor::report(ReportType type, std::uint8_t id) const {
  for (const auto& r : reports)
    if (r.type == type && r.id == id) return &r;
  return nullptr;
}

Usage ReportDescriptor::application_usage() const {
  for (const auto& c : collections)
    if (c.parent == -1 && c.kind == 1) return c.usage;
  return 0;
}

namespace {

// The kernel's HID_MAX_BUFFER_SIZE and its limit on one element's size.
constexpr std::uint32_t max_report_bytes = 16384;
constexpr std::uint32_t max_element_bits = 256;
constexpr std::size_t max_push_depth = 32;
constexpr std::size_t max_collection_depth = 64;

struct Globals {
  std::uint16_t usage_page = 0;
  std::int32_t logical_min = 0, logical_max = 0, physical_min = 0, physical_max = 0;
  bool logical_max_unsigned_raw = false, physical_max_unsigned_raw = false;
  std::uint32_t logical_max_raw = 0, physical_max_raw = 0;
  std::int8_t unit_exponent = 0;
  std::uint32_t unit = 0;
  std::uint32_t report_size = 0;
  std::uint32_t report_count = 0;
  std::uint8_t report_id = 0;
};

struct Locals {
  std::vector<UsageRange> usages;
  std::optional<Usage> usage_min;
  void clear() { *this = Locals{}; }
};

std::uint32_t unsigned_data(const std::uint8_t* p, int size) {
  std::uint32_t v = 0;
  for (int i = 0; i < size; ++i) v |= std::uint32_t(p[i]) << (8 * i);
  return v;
}

std::int32_t signed_data(const std::uint8_t* p, int size) {
  std::uint32_t v = unsigned_data(p, size);
  if (size == 1) return std::int8_t(v);
  if (size == 2) return std::int16_t(v);
  return std::int32_t(v);
}

// Items with sizes 1/2 name a usage on the current page; size 4 carries its own page.
Usage extend(std::uint32_t data, int size, std::uint16_t page) {
  return size == 4 ? Usage(data) : make_usage(page, std::uint16_t(data));
}

class Parser {
 public:
  explicit Parser(std::span<const std::uint8_t> b) : bytes_(b) {}

  ParseResult run() {
    std::size_t i = 0;
    while (i < bytes_.size()) {
      offset_ = i;
      std::uint8_t prefix = bytes_[i];
      if (prefix == 0xfe) {  // long item: bDataSize, bLongItemTag, data
        if (i + 3 > bytes_.size()) return fail("long item is truncated");
        std::size_t n = bytes_[i + 1];
        if (i + 3 + n > bytes_.size()) return fail("long item data is truncated");
        i += 3 + n;
        continue;
      }
      int size = prefix & 3;
      if (size == 3) size = 4;
      if (i + 1 + size > bytes_.size())
        return fail("item 0x" + hex(prefix) + " needs " + std::to_string(size) + " data bytes, " +
                    std::to_string(bytes_.size() - i - 1) + " left (descriptor truncated)");
      const std::uint8_t* data = &bytes_[i + 1];
      int type = (prefix >> 2) & 3;
      int tag = prefix >> 4;
      bool ok = type == 0 ? main_item(tag, data, size)
                : type == 1 ? global_item(tag, data, size)
                : type == 2 ? local_item(tag, data, size)
                            : fail_bool("reserved item type in prefix 0x" + hex(prefix));
      if (!ok) return result_error();
      i += 1 + size;
    }
    offset_ = bytes_.size();
    if (!open_.empty())
      return fail(count_of(open_.size(), "collection") + " not closed by End Collection");
    for (auto& [key, bits] : bits_) out_.reports.push_back({key.first, key.second, std::uint32_t(bits)});
    ParseResult r;
    r.descriptor = std::move(out_);
    return r;
  }

 private:
  static std::string hex(unsigned v) {
    char b[16];
    std::snprintf(b, sizeof b, "%02x", v);
    return b;
  }
  ParseResult fail(std::string msg) {
    error_ = std::move(msg);
    return result_error();
  }
  bool fail_bool(std::string msg) {
    error_ = std::move(msg);
    return false;
  }
  ParseResult result_error() {
    ParseResult r;
    r.error = "report descriptor byte " + std::to_string(offset_) + ": " + error_;
    r.offset = offset_;
    return r;
  }

  bool main_item(int tag, const std::uint8_t* data, int size) {
    std::uint32_t v = unsigned_data(data, size);
    switch (tag) {
      case 0x8: return field(ReportType::input, v);
      case 0x9: return field(ReportType::output, v);
      case 0xb: return field(ReportType::feature, v);
      case 0xa: {
        if (open_.size() >= max_collection_depth) return fail_bool("collections nested deeper than 64");
        Collection c;
        c.kind = std::uint8_t(v);
        c.usage = locals_.usages.empty() ? 0 : locals_.usages.front().first;
        c.parent = open_.empty() ? -1 : open_.back();
        out_.collections.push_back(c);
        open_.push_back(int(out_.collections.size() - 1));
        locals_.clear();
        return true;
      }
      case 0xc:
        if (open_.empty()) return fail_bool("End Collection without a matching Collection");
        open_.pop_back();
        locals_.clear();
        return true;
      default:
        return fail_bool("unknown main item tag 0x" + hex(unsigned(tag)));
    }
  }

  bool field(ReportType type, std::uint32_t flags) {
    const Globals& g = globals_;
    if (g.report_size > max_element_bits)
      return fail_bool("Report Size " + std::to_string(g.report_size) + " is larger than " +
                       std::to_string(max_element_bits) + " bits");
    if (out_.uses_report_ids && g.report_id == 0)
      return fail_bool("field before the first Report ID in a descriptor that uses report ids");
    std::uint64_t bits = std::uint64_t(g.report_size) * g.report_count;
    auto& used = bits_[{type, g.report_id}];
    if (used + bits > std::uint64_t(max_report_bytes) * 8)
      return fail_bool(std::string(to_string(type)) + " report " + std::to_string(g.report_id) + " would be " +
                       count_of((used + bits + 7) / 8, "byte") + "; at most " +
                       std::to_string(max_report_bytes) + " are allowed (Report Count too large?)");
    ReportItem it;
    it.type = type;
    it.report_id = g.report_id;
    it.bit_offset = used;
    it.bit_size = g.report_size;
    it.count = g.report_count;
    it.flags = flags;
    it.logical_min = g.logical_min;
    it.logical_max = g.logical_max;
    // A negative maximum above a non-negative minimum was meant unsigned (0x25 0xFF = 255).
    if (it.logical_max < it.logical_min && it.logical_min >= 0) it.logical_max = std::int32_t(std::min<std::uint32_t>(g.logical_max_raw, 0x7fffffff));
    it.physical_min = g.physical_min;
    it.physical_max = g.physical_max;
    if (it.physical_max < it.physical_min && it.physical_min >= 0) it.physical_max = std::int32_t(std::min<std::uint32_t>(g.physical_max_raw, 0x7fffffff));
    it.unit_exponent = g.unit_exponent;
    it.unit = g.unit;
    it.usages = std::move(locals_.usages);
    it.collection = open_.empty() ? -1 : open_.back();
    used += bits;
    out_.items.push_back(std::move(it));
    locals_.clear();
    return true;
  }

  bool global_item(int tag, const std::uint8_t* data, int size) {
    Globals& g = globals_;
    std::uint32_t u = unsigned_data(data, size);
    std::int32_t s = signed_data(data, size);
    switch (tag) {
      case 0x0: g.usage_page = std::uint16_t(u); return true;
      case 0x1: g.logical_min = s; return true;
      case 0x2: g.logical_max = s; g.logical_max_raw = u; return true;
      case 0x3: g.physical_min = s; return true;
      case 0x4: g.physical_max = s; g.physical_max_raw = u; return true;
      case 0x5: {  // a 4-bit two's complement nibble (HID 1.11, 6.2.2.7)
        int nib = int(u & 0xf);
        g.unit_exponent = std::int8_t(nib >= 8 ? nib - 16 : nib);
        return true;
      }
      case 0x6: g.unit = u; return true;
      case 0x7: g.report_size = u; return true;
      case 0x8:
        if (u == 0 || u > 255) return fail_bool("Report ID " + std::to_string(u) + " is not valid (1..255)");
        if (!out_.uses_report_ids && !bits_.empty())
          return fail_bool("Report ID " + std::to_string(u) +
                           " after fields that had none: the first byte of a report would be ambiguous");
        out_.uses_report_ids = true;
        g.report_id = std::uint8_t(u);
        return true;
      case 0x9: g.report_count = u; return true;
      case 0xa:
        if (stack_.size() >= max_push_depth) return fail_bool("Push nested deeper than 32");
        stack_.push_back(g);
        return true;
      case 0xb:
        if (stack_.empty()) return fail_bool("Pop without a matching Push");
        g = stack_.back();
        stack_.pop_back();
        return true;
      default:
        return fail_bool("unknown global item tag 0x" + hex(unsigned(tag)));
    }
  }

  bool local_item(int tag, const std::uint8_t* data, int size) {
    std::uint32_t u = unsigned_data(data, size);
    switch (tag) {
      case 0x0: {
        Usage us = extend(u, size, globals_.usage_page);
        locals_.usages.push_back({us, us});
        return true;
      }
      case 0x1: locals_.usage_min = extend(u, size, globals_.usage_page); return true;
      case 0x2: {
        Usage max = extend(u, size, globals_.usage_page);
        if (!locals_.usage_min) return fail_bool("Usage Maximum without Usage Minimum");
        Usage min = *locals_.usage_min;
        if (usage_page(max) != usage_page(min)) max = make_usage(usage_page(min), usage_id(max));
        if (max < min)
          return fail_bool("Usage Maximum 0x" + hex(usage_id(max)) + " is below Usage Minimum 0x" + hex(usage_id(min)));
        locals_.usages.push_back({min, max});
        locals_.usage_min.reset();
        return true;
      }
      // Designators, strings and delimiters carry nothing the channels need.
      case 0x3: case 0x4: case 0x5: case 0x7: case 0x8: case 0x9: case 0xa: return true;
      default:
        return fail_bool("unknown local item tag 0x" + hex(unsigned(tag)));
    }
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t offset_ = 0;
  std::string error_;
  ReportDescriptor out_;
  Globals globals_;
  Locals locals_;
  std::vector<Globals> stack_;
  std::vector<int> open_;
  std::map<std::pair<ReportType, std::uint8_t>, std::uint64_t> bits_;
};

}  // namespace

ParseResult parse_report_descriptor(std::span<const std::uint8_t> bytes) { return Parser(bytes).run(); }

}  // namespace pb::hid
