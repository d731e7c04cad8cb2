#include "links/mqtt/panel_directory.hpp"

#include <algorithm>

namespace pb::mqtt {

void PanelDirectory::set_own(std::string panel, const std::vector<std::string>& gives,
                             const std::vector<std::string>& takes) {
  own_ = std::move(panel);
  own_gives_ = gives;
  own_takes_ = takes;
  give_slot_.clear();
  take_slot_.clear();
  for (std::size_t i = 0; i < gives.size(); ++i) give_slot_.emplace(gives[i], i);
  for (std::size_t i = 0; i < takes.size(); ++i) take_slot_.emplace(takes[i], i);
  for (const auto& g : gives) to_judge_.insert(g);
  for (const auto& t : takes) to_judge_.insert(t);
}

const std::vector<std::size_t>& PanelDirectory::set_status(std::string_view panel, std::optional<bool> online) {
  affected_.clear();
  if (panel == own_) return affected_;
  auto it = panels_.find(panel);
  if (it == panels_.end()) it = panels_.emplace(std::string(panel), Panel{}).first;
  it->second.online = online;
  for (const auto& name : it->second.gives)
    if (auto t = take_slot_.find(name); t != take_slot_.end()) affected_.push_back(t->second);
  return affected_;
}

void PanelDirectory::set_gives(std::string_view panel, const std::vector<std::string>& names) {
  if (panel == own_) return;
  auto it = panels_.find(panel);
  if (it == panels_.end()) it = panels_.emplace(std::string(panel), Panel{}).first;
  const std::string& p = it->first;
  for (const auto& old : it->second.gives) {
    if (auto g = givers_.find(old); g != givers_.end()) {
      g->second.erase(p);
      if (g->second.empty()) givers_.erase(g);
    }
    to_judge_.insert(old);
  }
  it->second.gives = names;
  for (const auto& n : names) {
    givers_[n].insert(p);
    to_judge_.insert(n);
  }
}

void PanelDirectory::forget_others() {
  // Not judged again now: the replayed gives will be, one by one, and a conflict that is still
  // there then is not told twice (reported_ is kept).
  panels_.clear();
  givers_.clear();
}

bool PanelDirectory::publisher_online(std::size_t take) const {
  if (take >= own_takes_.size()) return false;
  const auto g = givers_.find(own_takes_[take]);
  if (g == givers_.end()) return true;  // nobody announces it
  for (const auto& p : g->second) {
    const auto it = panels_.find(p);
    if (it != panels_.end() && it->second.online.value_or(false)) return true;
  }
  return false;
}

std::vector<std::string> PanelDirectory::publishers(std::size_t take) const {
  if (take >= own_takes_.size()) return {};
  return givers_of(own_takes_[take]);
}

std::vector<std::string> PanelDirectory::other_givers(std::size_t give) const {
  if (give >= own_gives_.size()) return {};
  return givers_of(own_gives_[give]);
}

std::vector<std::string> PanelDirectory::givers_of(const std::string& dataref) const {
  const auto g = givers_.find(dataref);
  if (g == givers_.end()) return {};
  return {g->second.begin(), g->second.end()};  // a std::set: sorted
}

std::vector<PanelDirectory::Conflict> PanelDirectory::take_conflicts() {
  std::vector<Conflict> out;
  for (const auto& name : to_judge_) {
    const bool ours = give_slot_.count(name) != 0;
    if (!ours && take_slot_.count(name) == 0) continue;  // not this panel's business
    std::vector<std::string> panels = givers_of(name);
    if (ours) panels.insert(std::upper_bound(panels.begin(), panels.end(), own_), own_);
    if (panels.size() < 2) {
      reported_.erase(name);  // resolved: a new conflict later is told again
      continue;
    }
    auto& told = reported_[name];
    if (told == panels) continue;
    told = panels;
    out.push_back({name, std::move(panels)});
  }
  to_judge_.clear();
  return out;
}

}  // namespace pb::mqtt
