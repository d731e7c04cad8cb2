#include "drivers/mobiflight/board_session.hpp"

#include <boost/asio/post.hpp>

namespace pb::mobiflight {

namespace asio = boost::asio;

const char* to_string(BoardSession::Phase p) {
  switch (p) {
    case BoardSession::Phase::closed: return "closed";
    case BoardSession::Phase::booting: return "booting";
    case BoardSession::Phase::identifying: return "identifying";
    case BoardSession::Phase::reading_config: return "reading its config";
    case BoardSession::Phase::uploading: return "uploading its config";
    case BoardSession::Phase::verifying: return "checking the uploaded config";
    case BoardSession::Phase::triggering: return "reading its inputs";
    case BoardSession::Phase::ready: return "ready";
    case BoardSession::Phase::idle: return "idle";
  }
  return "?";
}

namespace {
// An entry and its "11," and ';' in the firmware's 94-byte command buffer.
constexpr std::size_t kMaxChunk = kMaxCommandBytes - 3;
}  // namespace

BoardSession::BoardSession(asio::io_context& loop, std::string port, SessionTiming timing)
    : loop_(loop), port_(loop, std::move(port), {.exclusive = true, .hangup_on_close = true}), timing_(timing), reply_timer_(loop), keepalive_timer_(loop) {
  port_.on_bytes = [this](std::span<const std::uint8_t> b) { on_bytes(b); };
  port_.on_drained = [this] {
    if (listener_) listener_->on_drained();
  };
  // Posted: the port reports from inside write(); handle it once that call is done.
  port_.on_lost = [this, alive = alive_](const std::string& why) {
    asio::post(loop_, [this, alive, why] {
      if (*alive) down(why);
    });
  };
}

BoardSession::~BoardSession() {
  *alive_ = false;
  reply_timer_.cancel();
  keepalive_timer_.cancel();
}

std::string BoardSession::what() const {
  return info_ ? "board " + info_->serial + " on " + port_.path() : "board on " + port_.path();
}

bool BoardSession::open(std::string* why) {
  decoder_.reset();
  info_.reset();
  config_.reset();
  std::string unsaid;
  if (!port_.open(why ? *why : unsaid)) return false;
  phase_ = Phase::booting;
  expect(Await::boot, timing_.boot_wait);
  return true;
}

void BoardSession::resume() {
  if (!port_.is_open()) return;
  keepalive_timer_.cancel();
  identify();
}

void BoardSession::close(std::chrono::milliseconds drain_limit) {
  reply_timer_.cancel();
  keepalive_timer_.cancel();
  await_ = Await::nothing;
  port_.close(drain_limit);
  phase_ = Phase::closed;
}

void BoardSession::write(const std::string& s) { port_.write(s); }

void BoardSession::send(std::string_view commands) {
  if (phase_ != Phase::ready) return;
  port_.write(commands);
}

void BoardSession::expect(Await what, std::chrono::milliseconds within) {
  await_ = what;
  reply_timer_.expires_after(within);
  reply_timer_.async_wait([this, alive = alive_](const boost::system::error_code& ec) {
    if (!ec && *alive) timed_out();
  });
}

void BoardSession::timed_out() {
  const auto awaited = await_;
  await_ = Await::nothing;
  switch (awaited) {
    case Await::boot: return identify();  // no boot message: a board that did not reset answers anyway
    case Await::info:
      if (++tries_ < 3) {
        scratch_.clear();
        get_info(scratch_);
        write(scratch_);
        return expect(Await::info, timing_.reply_timeout);
      }
      return down("no answer to kGetInfo (9;) in 3 tries of " + std::to_string(timing_.reply_timeout.count()) +
                  " ms: not a MobiFlight board, or it does not run");
    case Await::config: return down(what() + ": no answer to kGetConfig (12;) within " + std::to_string(timing_.reply_timeout.count()) + " ms");
    case Await::reset_ok:
    case Await::chunk:
    case Await::saved:
    case Await::activated: return down(what() + ": no answer while uploading its config (within " + std::to_string(timing_.reply_timeout.count()) + " ms)");
    case Await::retrigger: return become_ready();  // the states came; the end marker did not
    case Await::keepalive:
      if (++keepalive_misses_ >= 2) return down(what() + ": stopped answering (kGetInfo twice unanswered)");
      if (listener_) listener_->on_status("no answer to the keepalive kGetInfo within " + std::to_string(timing_.reply_timeout.count()) + " ms");
      return arm_keepalive();
    case Await::nothing: return;
  }
}

void BoardSession::identify() {
  phase_ = Phase::identifying;
  tries_ = 0;
  scratch_.clear();
  get_info(scratch_);
  write(scratch_);
  expect(Await::info, timing_.reply_timeout);
}

void BoardSession::read_config() {
  phase_ = phase_ == Phase::uploading ? Phase::verifying : Phase::reading_config;
  scratch_.clear();
  get_config(scratch_);
  write(scratch_);
  expect(Await::config, timing_.reply_timeout);
}

void BoardSession::on_bytes(std::span<const std::uint8_t> bytes) {
  decoder_.feed(bytes, [this](const Message& m) { on_message(m); });
}

void BoardSession::on_message(const Message& m) {
  std::string why;
  auto e = parse_event(m, &why);
  if (!e) {
    ++dropped_;
    return;
  }
  // An unasked boot message: the board restarted (during the boot wait it is the one we wait for).
  if (std::holds_alternative<ConfigActivatedEvent>(*e) && await_ != Await::activated) {
    if (await_ == Await::boot) {
      reply_timer_.cancel();
      await_ = Await::nothing;
      return identify();
    }
    if (phase_ == Phase::booting || phase_ == Phase::closed) return;
    reply_timer_.cancel();
    keepalive_timer_.cancel();
    await_ = Await::nothing;
    if (listener_) listener_->on_reset(what() + " restarted (boot message while " + to_string(phase_) + ")");
    return identify();
  }
  switch (await_) {
    case Await::info:
      if (auto* info = std::get_if<InfoEvent>(&*e); info && info->args.size() == 5) {
        reply_timer_.cancel();
        await_ = Await::nothing;
        info_ = board_info(*info);
        const bool go_on = listener_ ? listener_->on_identified(*info_) : true;
        if (!go_on) {
          phase_ = Phase::idle;
          return;
        }
        return read_config();
      }
      break;
    case Await::config:
      if (auto* info = std::get_if<InfoEvent>(&*e); info && info->args.size() <= 1) {
        reply_timer_.cancel();
        await_ = Await::nothing;
        const std::string text = info->args.empty() ? std::string() : info->args.front();
        auto c = parse_board_config(text, &why);
        if (!c) return trouble(what() + " holds a config this driver cannot read (" + why + ")");
        return got_config(*c);
      }
      break;
    case Await::reset_ok:
      if (std::holds_alternative<StatusEvent>(*e)) {
        reply_timer_.cancel();
        await_ = Await::nothing;
        return next_chunk();
      }
      break;
    case Await::chunk:
      if (auto* s = std::get_if<StatusEvent>(&*e)) {
        reply_timer_.cancel();
        await_ = Await::nothing;
        if (s->text == "-1")
          return trouble(what() + " refused its config: it does not fit the board's EEPROM (" +
                         std::to_string(desired_ ? desired_->text().size() : 0) + " characters)");
        return next_chunk();
      }
      break;
    case Await::saved:
      if (std::holds_alternative<ConfigSavedEvent>(*e)) {
        reply_timer_.cancel();
        scratch_.clear();
        activate_config(scratch_);
        write(scratch_);
        return expect(Await::activated, timing_.reply_timeout);
      }
      break;
    case Await::activated:
      if (std::holds_alternative<ConfigActivatedEvent>(*e)) {
        reply_timer_.cancel();
        await_ = Await::nothing;
        return read_config();  // what does it hold now?
      }
      break;
    case Await::keepalive:
      if (auto* info = std::get_if<InfoEvent>(&*e); info && info->args.size() == 5) {
        reply_timer_.cancel();
        await_ = Await::nothing;
        keepalive_misses_ = 0;
        return arm_keepalive();
      }
      break;
    default: break;
  }
  handle_ready_event(*e);
}

void BoardSession::handle_ready_event(const Event& e) {
  const bool inputs_flow = phase_ == Phase::triggering || phase_ == Phase::ready;
  if (std::holds_alternative<RetriggerDoneEvent>(e)) {
    if (await_ == Await::retrigger) {
      reply_timer_.cancel();
      await_ = Await::nothing;
      become_ready();
    }
    return;
  }
  if (auto* s = std::get_if<StatusEvent>(&e)) {
    // "na" is the firmware's answer to a command it does not know; the rest are its complaints.
    if (phase_ == Phase::ready && listener_)
      listener_->on_status(s->text == "na" ? "the board did not know a command (n/a)" : "the board says: " + s->text);
    return;
  }
  if (std::holds_alternative<InfoEvent>(e) || std::holds_alternative<DebugEvent>(e) ||
      std::holds_alternative<ConfigSavedEvent>(e) || std::holds_alternative<ConfigActivatedEvent>(e))
    return;  // an answer to nothing we asked (a late one): ignored
  if (!inputs_flow) return;  // before the trigger: the trigger reports every state anyway
  if (listener_) listener_->on_input(e);
}

void BoardSession::got_config(const BoardConfig& c) {
  config_ = c;
  if (phase_ == Phase::verifying) {
    if (desired_ && !c.same_as(*desired_))
      return trouble(what() + " holds '" + c.text() + "' after the upload of '" + desired_->text() + "'");
    if (listener_ && !listener_->on_config(c)) {
      phase_ = Phase::idle;
      return;
    }
    return trigger_inputs();
  }
  uploaded_ = false;
  desired_.reset();
  if (plan_ && info_) {
    std::string why;
    auto d = desired_config(*plan_, info_->type, &why);
    if (!d) return trouble(why);
    desired_ = std::move(*d);
    for (const auto& dev : desired_->devices)
      if (dev.text().size() > kMaxChunk)
        return trouble("the config entry '" + dev.text() + "' is longer than the board takes in one command (" +
                       std::to_string(kMaxChunk) + " characters): shorten the name");
    if (!c.same_as(*desired_)) return start_upload();
  }
  if (listener_ && !listener_->on_config(c)) {
    phase_ = Phase::idle;
    return;
  }
  trigger_inputs();
}

void BoardSession::start_upload() {
  phase_ = Phase::uploading;
  uploaded_ = true;
  ++uploads_;
  chunks_ = config_chunks(*desired_, kMaxChunk);
  next_chunk_ = 0;
  scratch_.clear();
  reset_config(scratch_);
  write(scratch_);
  expect(Await::reset_ok, timing_.reply_timeout);
}

void BoardSession::next_chunk() {
  scratch_.clear();
  if (next_chunk_ < chunks_.size()) {
    // One chunk at a time: the firmware writes each to EEPROM (3.4 ms a byte on an AVR) before
    // it reads on, and its receive buffer holds 96 bytes.
    set_config(scratch_, chunks_[next_chunk_++]);
    write(scratch_);
    return expect(Await::chunk, timing_.reply_timeout);
  }
  save_config(scratch_);
  write(scratch_);
  expect(Await::saved, timing_.reply_timeout);
}

void BoardSession::trigger_inputs() {
  phase_ = Phase::triggering;
  scratch_.clear();
  trigger(scratch_);
  write(scratch_);
  expect(Await::retrigger, timing_.reply_timeout);
}

void BoardSession::become_ready() {
  phase_ = Phase::ready;
  keepalive_misses_ = 0;
  scratch_.clear();
  set_power_saving(scratch_, false);  // the firmware's idle timer: restarted now and at every keepalive
  write(scratch_);
  arm_keepalive();
  if (listener_) listener_->on_ready(uploaded_);
}

void BoardSession::arm_keepalive() {
  keepalive_timer_.expires_after(timing_.keepalive);
  keepalive_timer_.async_wait([this, alive = alive_](const boost::system::error_code& ec) {
    if (ec || !*alive || phase_ != Phase::ready) return;
    scratch_.clear();
    set_power_saving(scratch_, false);
    get_info(scratch_);
    write(scratch_);
    expect(Await::keepalive, timing_.reply_timeout);
  });
}

void BoardSession::down(const std::string& why) {
  if (phase_ == Phase::closed) return;
  close(std::chrono::milliseconds(0));
  if (listener_) listener_->on_down(why);
}

void BoardSession::trouble(const std::string& why) {
  reply_timer_.cancel();
  await_ = Await::nothing;
  phase_ = Phase::idle;
  if (listener_) listener_->on_trouble(why);
}

}  // namespace pb::mobiflight
