#pragma once
// A text (byte) dataref over UDP: X-Plane's RREF carries numbers only, so a text is read as its
// elements, NAME[0] .. NAME[n-1], one byte each (sent as a float), and put together here. It is
// whole only when every element has come since the last outage: a text assembled from some new
// bytes and some old ones would show a station id nobody tuned. Pure.
#include <string>
#include <vector>

namespace pb::xplane {

class TextElements {
 public:
  explicit TextElements(int length);

  // The subscriptions: "NAME[0]" .. "NAME[length-1]".
  std::vector<std::string> element_names(const std::string& name) const;
  // Element i's value; true when the text is whole now (every element since reset()).
  bool on_element(int i, double value);
  // The link went silent: every element must come again.
  void reset();
  bool whole() const { return missing_ == 0; }
  // The bytes up to the first NUL (X-Plane pads its C strings with zeros).
  std::string text() const;
  int length() const { return static_cast<int>(bytes_.size()); }

 private:
  std::string bytes_;
  std::vector<char> seen_;
  int missing_ = 0;
};

}  // namespace pb::xplane
