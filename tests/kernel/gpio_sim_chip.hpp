#pragma once
// For VM tests: a gpio-sim chip made through configfs (the module is built by
// build-gpio-sim.sh), the lines' pulls set through sysfs (what a switch or a key does to an
// input) and the driven values read back (what a lamp or a stepper driver board would see).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace pb::test {

namespace gpio_sim_fs = std::filesystem;

inline constexpr const char* kGpioSimConfig = "/sys/kernel/config/gpio-sim";

inline std::string read_sys(const gpio_sim_fs::path& p) {
  std::ifstream f(p);
  std::string s;
  std::getline(f, s);
  return s;
}

inline void write_sys(const gpio_sim_fs::path& p, const std::string& v) {
  std::ofstream f(p);
  f << v;
  f.flush();
  ASSERT_TRUE(f.good()) << "writing '" << v << "' to " << p;
}

// configfs mounted and gpio-sim loaded, or a failure that says which.
inline void require_gpio_sim() {
  std::system("mount -t configfs none /sys/kernel/config 2>/dev/null");
  ASSERT_TRUE(gpio_sim_fs::exists(kGpioSimConfig)) << "gpio-sim not loaded (configfs has no gpio-sim)";
}

// A chip of `lines` lines labelled `label`, some named; live on construction, removed (as if
// unplugged) by remove() or the destructor.
class GpioSimChip {
 public:
  GpioSimChip(const std::string& dir_name, const std::string& label, unsigned lines,
              const std::map<unsigned, std::string>& names = {})
      : dir_(gpio_sim_fs::path(kGpioSimConfig) / dir_name) {
    gpio_sim_fs::create_directory(dir_);
    gpio_sim_fs::create_directory(dir_ / "bank0");
    write_sys(dir_ / "bank0" / "num_lines", std::to_string(lines));
    write_sys(dir_ / "bank0" / "label", label);
    for (const auto& [off, name] : names) {
      const auto l = dir_ / "bank0" / ("line" + std::to_string(off));
      gpio_sim_fs::create_directory(l);
      write_sys(l / "name", name);
      lines_.push_back(l);
    }
    write_sys(dir_ / "live", "1");
    chip_ = read_sys(dir_ / "bank0" / "chip_name");
    sys_ = gpio_sim_fs::path("/sys/devices/platform") / read_sys(dir_ / "dev_name") / chip_;
  }
  ~GpioSimChip() { remove(); }
  GpioSimChip(const GpioSimChip&) = delete;
  GpioSimChip& operator=(const GpioSimChip&) = delete;

  const std::string& chip() const { return chip_; }  // gpiochipN
  // The level the outside world puts on an input line.
  void pull(unsigned line, bool up) { write_sys(line_dir(line) / "pull", up ? "pull-up" : "pull-down"); }
  // The physical level the chip's user drives (or the pull, when nobody drives it).
  int value(unsigned line) const { return std::stoi(read_sys(line_dir(line) / "value")); }

  void remove() {
    if (removed_) return;
    removed_ = true;
    write_sys(dir_ / "live", "0");
    for (const auto& l : lines_) gpio_sim_fs::remove(l);
    gpio_sim_fs::remove(dir_ / "bank0");
    gpio_sim_fs::remove(dir_);
  }

 private:
  gpio_sim_fs::path line_dir(unsigned line) const { return sys_ / ("sim_gpio" + std::to_string(line)); }
  gpio_sim_fs::path dir_, sys_;
  std::vector<gpio_sim_fs::path> lines_;
  std::string chip_;
  bool removed_ = false;
};

}  // namespace pb::test
