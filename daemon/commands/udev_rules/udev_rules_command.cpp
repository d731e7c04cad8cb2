// `panelbridge udev-rules --config FILE`: udev rules for exactly the devices a panel names,
// so the service's group can open them and a user never writes rules by hand.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "daemon/commands/udev_rules/udev_rules_command.hpp"
#include "daemon/families/families.hpp"
#include "daemon/commands/udev_rules/udev_rules.hpp"

namespace pb::daemon {

std::string udev_rules_for(const config::PanelConfig& panel, const std::vector<ParsedDevice>& devices,
                           const std::string& group) {
  std::string out = "# udev rules for panel " + panel.panel + " (" + panel.file +
                    "), made by panelbridge udev-rules.\n"
                    "# Install: sudo panelbridge udev-rules --config FILE --install (writes /etc/udev/rules.d/"
                    "61-panelbridge-" + panel.panel + ".rules, reloads udev)\n";
  const std::string grant = ", GROUP=\"" + group + "\", MODE=\"0660\"\n";
  for (const auto& d : devices) {
    out += "# device " + d.spec->name + " (" + d.family->name + ")\n";
    // The family says what matches its node; every rule line (not a comment) is granted.
    std::istringstream lines(d.family->udev_rules(d.settings));
    for (std::string line; std::getline(lines, line);)
      out += line + (line.rfind("#", 0) == 0 ? "\n" : grant);
  }
  return out + systemd_dropins_advice(panel, devices);
}

std::string systemd_dropins_advice(const config::PanelConfig& panel, const std::vector<ParsedDevice>& devices) {
  std::vector<std::pair<const DropIn*, std::string>> wanted;  // the drop-in, which devices
  for (const auto& d : devices) {
    const DropIn* drop_in = d.family->drop_in;
    if (!drop_in) continue;
    auto it = std::find_if(wanted.begin(), wanted.end(), [&](const auto& w) { return w.first == drop_in; });
    if (it == wanted.end()) wanted.emplace_back(drop_in, d.spec->name);
    else it->second += ", " + d.spec->name;
  }
  if (wanted.empty()) return "";
  const std::string dir = "/etc/systemd/system/panelbridge@" + panel.panel + ".service.d/";
  std::string out = "# systemd: the unit allows only local and Internet sockets; this panel's devices want more.\n";
  for (const auto& [drop_in, who] : wanted) out += std::string("#   ") + drop_in->file + " for " + who + " (" + drop_in->why + ")\n";
  out += "# Install them for this instance (as root):\n";
  for (const auto& [drop_in, who] : wanted)
    out += std::string("#   install -D -m 644 /usr/share/panelbridge/systemd/") + drop_in->file + " " + dir + drop_in->file + "\n";
  out += "#   systemctl daemon-reload && systemctl restart panelbridge@" + panel.panel + "\n";
  return out;
}

namespace {

// Runs `argv` (found on PATH), waits; its exit status, or -1 when it could not be started.
int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawnp(&pid, a[0], nullptr, nullptr, a.data(), environ) != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool is_udev_rules_dir(const std::string& dir) {
  const auto d = std::filesystem::weakly_canonical(dir);
  for (const char* known : {"/etc/udev/rules.d", "/run/udev/rules.d", "/usr/lib/udev/rules.d", "/lib/udev/rules.d"})
    if (d == std::filesystem::weakly_canonical(known)) return true;
  return false;
}

// udevadm control --reload, then trigger for the subsystems the rules name (devices already
// plugged in get their group now, not at the next replug).
int reload_udev(const std::string& rules, const std::string& dir) {
  if (!is_udev_rules_dir(dir)) {
    std::cout << "udev does not read " << dir << ": not reloaded\n";
    return 0;
  }
  if (!std::filesystem::exists("/run/udev/control")) {
    std::cout << "udev is not running here (no /run/udev/control): the rules apply when it starts\n";
    return 0;
  }
  if (run_program({"udevadm", "control", "--reload"}) != 0) {
    std::cerr << "panelbridge udev-rules: 'udevadm control --reload' failed; the rules apply at the next boot\n";
    return 1;
  }
  std::vector<std::string> trigger{"udevadm", "trigger", "--action=change"};
  for (const auto& s : udev_subsystems(rules)) trigger.push_back("--subsystem-match=" + s);
  if (trigger.size() == 3) return 0;  // no device node: nothing to re-apply
  if (run_program(trigger) != 0) {
    std::cerr << "panelbridge udev-rules: 'udevadm trigger' failed; replug the devices or reboot\n";
    return 1;
  }
  std::cout << "udev reloaded; re-triggered:";
  for (std::size_t i = 3; i < trigger.size(); ++i) std::cout << " " << trigger[i].substr(18);
  std::cout << "\n";
  return 0;
}

int install(const UdevRulesArgs& args, const std::string& panel, const std::string& rules) {
  if (::geteuid() != 0 && ::access(args.rules_dir.c_str(), W_OK) != 0) {
    std::cerr << "panelbridge udev-rules --install: writing " << args.rules_dir
              << " and reloading udev needs root; run: sudo panelbridge udev-rules --config " << args.config
              << " --install (or leave out --install to print the rules)\n";
    return 1;
  }
  std::string why;
  const auto path = install_udev_rules(args.rules_dir, panel, rules, &why);
  if (!path) {
    std::cerr << "panelbridge udev-rules --install: " << why << "\n";
    return 1;
  }
  std::cout << "wrote " << *path << "\n";
  return reload_udev(rules, args.rules_dir);
}

}  // namespace

int run_udev_rules(const UdevRulesArgs& args) {
  Diagnostics diags;
  auto panel = config::load_panel(args.config, diags);
  std::vector<ParsedDevice> devices;
  if (panel) devices = parse_devices(*panel, diags);
  std::cerr << diags.format();
  if (!panel || diags.has_errors()) return 2;
  const std::string rules = udev_rules_for(*panel, devices, args.group);
  if (args.install) return install(args, panel->panel, rules);
  std::cout << rules;
  return 0;
}

}  // namespace pb::daemon
