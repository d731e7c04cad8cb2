#include "links/xplane/udp/text_elements.hpp"

#include <algorithm>
#include <cmath>

namespace pb::xplane {

TextElements::TextElements(int length)
    : bytes_(static_cast<std::size_t>(std::max(length, 1)), '\0'),
      seen_(bytes_.size(), 0),
      missing_(static_cast<int>(bytes_.size())) {}

std::vector<std::string> TextElements::element_names(const std::string& name) const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < bytes_.size(); ++i) out.push_back(name + "[" + std::to_string(i) + "]");
  return out;
}

bool TextElements::on_element(int i, double value) {
  if (i < 0 || static_cast<std::size_t>(i) >= bytes_.size()) return whole();
  // A byte as a float: 0..255 (a signed char dataref may say -1..-128 for the high half).
  const double v = std::isfinite(value) ? std::round(value) : 0;
  bytes_[static_cast<std::size_t>(i)] = static_cast<char>(static_cast<unsigned char>(static_cast<int>(std::clamp(v, -128.0, 255.0)) & 0xFF));
  if (!seen_[static_cast<std::size_t>(i)]) {
    seen_[static_cast<std::size_t>(i)] = 1;
    --missing_;
  }
  return whole();
}

void TextElements::reset() {
  std::fill(seen_.begin(), seen_.end(), 0);
  missing_ = static_cast<int>(seen_.size());
}

std::string TextElements::text() const { return bytes_.substr(0, bytes_.find('\0')); }

}  // namespace pb::xplane
