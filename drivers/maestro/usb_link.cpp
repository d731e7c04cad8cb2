#include "drivers/maestro/usb_link.hpp"

#include <libusb.h>

#include <cstdio>

namespace pb::maestro {

namespace {

std::string hex4(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04x", v & 0xFFFF);
  return b;
}

bool is_loss(int rc) { return rc == LIBUSB_ERROR_NO_DEVICE || rc == LIBUSB_ERROR_IO || rc == LIBUSB_ERROR_NOT_FOUND; }

}  // namespace

struct UsbLink::State {
  const Model* want_model;
  std::optional<std::string> want_serial;
  libusb_context* ctx = nullptr;
  libusb_device_handle* handle = nullptr;
  const Model* model = nullptr;

  std::string wanted() const {
    std::string ids;
    if (want_model) ids = hex4(kVendorId) + ":" + hex4(want_model->product_id) + " (" + want_model->product + ")";
    else {
      ids = hex4(kVendorId) + ":";
      for (const auto& m : models()) ids += (ids.back() == ':' ? "" : "/") + hex4(m.product_id);
    }
    return "Maestro on USB " + ids + (want_serial ? " with serial " + *want_serial : "");
  }

  bool open(std::string& what) {
    close();
    if (int rc = libusb_init(&ctx); rc != 0) {
      ctx = nullptr;
      what = "libusb_init: " + std::string(libusb_strerror(rc));
      return false;
    }
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(ctx, &list);
    if (n < 0) {
      what = "USB device list: " + std::string(libusb_strerror(static_cast<int>(n)));
      close();
      return false;
    }
    std::string found;
    for (ssize_t i = 0; i < n && !handle; ++i) {
      libusb_device_descriptor d{};
      if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != kVendorId) continue;
      const Model* m = model_by_product_id(d.idProduct);
      const std::string id = hex4(d.idVendor) + ":" + hex4(d.idProduct);
      libusb_device_handle* h = nullptr;
      if (int rc = libusb_open(list[i], &h); rc != 0) {
        found += (found.empty() ? "" : "; ") + id + " (cannot open: " + libusb_strerror(rc) + ")";
        continue;
      }
      std::string serial;
      unsigned char buf[128];
      if (d.iSerialNumber && libusb_get_string_descriptor_ascii(h, d.iSerialNumber, buf, sizeof buf) > 0)
        serial = reinterpret_cast<const char*>(buf);
      found += (found.empty() ? "" : "; ") + id + (m ? std::string(" ") + m->product : std::string(" (not a Maestro)")) +
               (serial.empty() ? "" : " serial " + serial);
      const bool fits = m && (!want_model || m == want_model) && (!want_serial || *want_serial == serial);
      if (!fits) {
        libusb_close(h);
        continue;
      }
      handle = h;
      model = m;
      what = std::string(m->product) + " on USB " + id + (serial.empty() ? "" : " serial " + serial);
    }
    libusb_free_device_list(list, 1);
    if (!handle) {
      what = "no " + wanted() + "; Pololu devices found: " + (found.empty() ? "none" : found);
      close();
      return false;
    }
    return true;
  }

  void close() {
    if (handle) libusb_close(handle);
    handle = nullptr;
    if (ctx) libusb_exit(ctx);
    ctx = nullptr;
  }

  int transfer(const ControlRequest& r, unsigned char* data) {
    return libusb_control_transfer(handle, r.request_type, r.request, r.value, r.index, data, r.length,
                                   static_cast<unsigned>(kTransferTimeout.count()));
  }
};

UsbLink::UsbLink(const Model* model, std::optional<std::string> serial) : state_(std::make_unique<State>()) {
  state_->want_model = model;
  state_->want_serial = std::move(serial);
}

UsbLink::~UsbLink() { state_->close(); }

bool UsbLink::open(std::string& what) { return state_->open(what); }
void UsbLink::close() { state_->close(); }
bool UsbLink::is_open() const { return state_->handle != nullptr; }
unsigned UsbLink::channel_count() const { return state_->model ? state_->model->channels : 0; }

void UsbLink::send(std::span<const Command> commands) {
  // The native USB interface has one SET_TARGET request per channel: several targets are
  // several control transfers.
  std::vector<Command> single;
  for (const auto& c : commands) {
    if (c.kind != Command::Kind::targets) {
      single.push_back(c);
      continue;
    }
    for (std::size_t i = 0; i < c.targets.size(); ++i)
      single.push_back({Command::Kind::target, static_cast<std::uint8_t>(c.channel + i), c.targets[i], {}});
  }
  for (const auto& c : single) {
    if (!state_->handle) return;
    ControlRequest r;
    switch (c.kind) {
      case Command::Kind::target: r = set_target_request(c.channel, c.value); break;
      case Command::Kind::speed: r = set_speed_request(c.channel, c.value); break;
      case Command::Kind::acceleration: r = set_acceleration_request(c.channel, c.value); break;
      case Command::Kind::targets: continue;  // expanded above
    }
    const int rc = state_->transfer(r, nullptr);
    if (rc < 0 && is_loss(rc)) {
      state_->close();
      if (on_lost) on_lost(std::string("USB: ") + libusb_strerror(rc));
      return;
    }
    // A timeout or stall on one command: the next write of that channel sends it again.
  }
}

void UsbLink::query(const std::vector<std::uint8_t>& channels, Reply reply) {
  if (!state_->handle) return reply(std::nullopt, "USB device is not open");
  const Model& m = *state_->model;
  std::vector<std::vector<std::uint8_t>> answers;
  for (const auto& r : poll_requests(m)) {
    std::vector<std::uint8_t> buf(r.length);
    const int rc = state_->transfer(r, buf.data());
    if (rc < 0) {
      if (is_loss(rc)) {
        state_->close();
        if (on_lost) on_lost(std::string("USB: ") + libusb_strerror(rc));
        return;
      }
      return reply(std::nullopt, "USB request 0x" + hex4(r.request).substr(2) + ": " + libusb_strerror(rc));
    }
    buf.resize(static_cast<std::size_t>(rc));
    answers.push_back(std::move(buf));
  }
  std::string why;
  auto status = decode_poll(m, answers, why);
  if (!status) return reply(std::nullopt, "USB: " + why);
  // GET_VARIABLES leaves the error register as it is; clear it so that, as with the serial Get
  // Errors, each poll reports the errors since the previous one.
  if (status->errors != 0) state_->transfer(clear_errors_request(), nullptr);
  PollResult out;
  out.errors = status->errors;
  for (auto c : channels) out.positions.push_back(c < status->positions.size() ? status->positions[c] : 0);
  reply(out, "");
}

}  // namespace pb::maestro
