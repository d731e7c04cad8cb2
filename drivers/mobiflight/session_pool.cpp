#include "drivers/mobiflight/session_pool.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

namespace pb::mobiflight {

struct SessionPool::Entry {
  std::unique_ptr<BoardSession> session;
  std::unique_ptr<boost::asio::steady_timer> timer;
};

SessionPool& SessionPool::of(boost::asio::io_context& loop) { return boost::asio::use_service<SessionPool>(loop); }

SessionPool::SessionPool(boost::asio::io_context& loop) : boost::asio::io_context::service(loop) {}

void SessionPool::shutdown() {
  for (auto& e : entries_)
    if (e->session) e->session->close();
  entries_.clear();
}

bool same_node(const std::string& a, const std::string& b) {
  if (a == b) return true;
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void SessionPool::park(std::unique_ptr<BoardSession> s, std::chrono::milliseconds keep) {
  if (!s) return;
  auto& loop = get_io_context();
  auto e = std::make_shared<Entry>();
  e->session = std::move(s);
  std::weak_ptr<Entry> w = e;
  auto expire = [this, w] {
    auto entry = w.lock();
    if (!entry) return;
    if (entry->session) entry->session->close();
    entries_.erase(std::remove(entries_.begin(), entries_.end(), entry), entries_.end());
  };
  if (keep.count() == 0) {
    boost::asio::post(loop, expire);
  } else {
    e->timer = std::make_unique<boost::asio::steady_timer>(loop, keep);
    e->timer->async_wait([expire](const boost::system::error_code& ec) {
      if (!ec) expire();
    });
  }
  entries_.push_back(std::move(e));
}

std::unique_ptr<BoardSession> SessionPool::claim_port(const std::string& port) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if ((*it)->session && same_node((*it)->session->port(), port)) {
      auto s = std::move((*it)->session);
      if ((*it)->timer) (*it)->timer->cancel();
      entries_.erase(it);
      return s;
    }
  return nullptr;
}

std::unique_ptr<BoardSession> SessionPool::claim_serial(const std::string& serial) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if ((*it)->session && (*it)->session->info() && (*it)->session->info()->serial == serial) {
      auto s = std::move((*it)->session);
      if ((*it)->timer) (*it)->timer->cancel();
      entries_.erase(it);
      return s;
    }
  return nullptr;
}

bool SessionPool::parked(const std::string& port) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e->session && same_node(e->session->port(), port); });
}

std::size_t SessionPool::size() const { return entries_.size(); }

}  // namespace pb::mobiflight
