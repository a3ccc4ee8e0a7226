#include "mcswarm/core/cpu_count.hpp"

#include <sched.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace mcswarm {
namespace cpu_count_detail {
namespace {

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\n' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\n' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

std::optional<std::int64_t> to_integer(std::string_view text) {
  text = trimmed(text);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// ceil(quota / period), at least 1; nothing for a non-positive quota or period (no limit).
std::optional<unsigned> cpus_from_quota(std::int64_t quota, std::int64_t period) {
  if (quota <= 0 || period <= 0) return std::nullopt;
  const std::int64_t cpus = quota / period + (quota % period != 0 ? 1 : 0);
  return static_cast<unsigned>(std::clamp<std::int64_t>(cpus, 1, 1 << 20));
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  while (!line.empty()) {
    const auto start = line.find_first_not_of(' ');
    if (start == std::string_view::npos) break;
    line.remove_prefix(start);
    const auto end = line.find(' ');
    out.push_back(line.substr(0, end));
    if (end == std::string_view::npos) break;
    line.remove_prefix(end);
  }
  return out;
}

std::vector<std::string_view> lines(std::string_view text) {
  std::vector<std::string_view> out;
  while (!text.empty()) {
    const auto end = text.find('\n');
    out.push_back(text.substr(0, end));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return out;
}

}  // namespace

std::optional<unsigned> cpus_from_cpu_max(std::string_view text) {
  const auto fields = words(trimmed(text));
  if (fields.size() != 2 || fields[0] == "max") return std::nullopt;
  const auto quota = to_integer(fields[0]);
  const auto period = to_integer(fields[1]);
  if (!quota || !period) return std::nullopt;
  return cpus_from_quota(*quota, *period);
}

std::optional<unsigned> cpus_from_cfs(std::string_view quota_text, std::string_view period_text) {
  const auto quota = to_integer(quota_text);
  const auto period = to_integer(period_text);
  if (!quota || !period) return std::nullopt;
  return cpus_from_quota(*quota, *period);
}

std::vector<CgroupEntry> parse_proc_cgroup(std::string_view text) {
  std::vector<CgroupEntry> entries;
  for (const std::string_view line : lines(text)) {
    const auto first = line.find(':');
    if (first == std::string_view::npos) continue;
    const auto second = line.find(':', first + 1);
    if (second == std::string_view::npos) continue;
    entries.push_back({std::string(line.substr(first + 1, second - first - 1)), std::string(line.substr(second + 1))});
  }
  return entries;
}

std::vector<CgroupMount> parse_cgroup_mounts(std::string_view mountinfo) {
  std::vector<CgroupMount> mounts;
  for (const std::string_view line : lines(mountinfo)) {
    const auto fields = words(line);
    const auto separator = std::find(fields.begin(), fields.end(), "-");
    if (fields.size() < 5 || separator == fields.end() || fields.end() - separator < 4) continue;
    const std::string_view type = *(separator + 1);
    if (type != "cgroup" && type != "cgroup2") continue;
    mounts.push_back({std::string(fields[3]), std::string(fields[4]), type == "cgroup2", std::string(*(separator + 3))});
  }
  return mounts;
}

}  // namespace cpu_count_detail

namespace {

using namespace cpu_count_detail;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool has_controller(std::string_view list, std::string_view controller) {
  while (!list.empty()) {
    const auto comma = list.find(',');
    if (list.substr(0, comma) == controller) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

// The folder of cgroup `path` in a mount whose root is `root`, and each of its ancestors up to the
// mount point, deepest first; empty if the cgroup lies outside the mount.
std::vector<std::filesystem::path> cgroup_folders(const CgroupMount& mount, std::string_view path) {
  std::string_view relative = path;
  if (mount.root != "/") {
    if (relative.substr(0, mount.root.size()) != mount.root) return {};
    relative.remove_prefix(mount.root.size());
  }
  while (!relative.empty() && relative.front() == '/') relative.remove_prefix(1);
  std::vector<std::filesystem::path> folders;
  std::filesystem::path folder = std::filesystem::path(mount.mount_point) / std::string(relative);
  const std::filesystem::path top(mount.mount_point);
  for (;;) {
    folders.push_back(folder);
    if (folder == top || !folder.has_parent_path() || folder.parent_path() == folder) break;
    folder = folder.parent_path();
  }
  return folders;
}

std::optional<unsigned> cgroup_limit() {
  const auto entries = parse_proc_cgroup(read_text("/proc/self/cgroup"));
  const auto mounts = parse_cgroup_mounts(read_text("/proc/self/mountinfo"));
  std::optional<unsigned> limit;
  const auto tighten = [&limit](std::optional<unsigned> cpus) {
    if (cpus) limit = limit ? std::min(*limit, *cpus) : *cpus;
  };
  for (const CgroupEntry& entry : entries) {
    for (const CgroupMount& mount : mounts) {
      if (entry.controllers.empty() && mount.version2) {
        for (const auto& folder : cgroup_folders(mount, entry.path)) tighten(cpus_from_cpu_max(read_text(folder / "cpu.max")));
      } else if (!entry.controllers.empty() && !mount.version2 && has_controller(entry.controllers, "cpu") &&
                 has_controller(mount.options, "cpu")) {
        for (const auto& folder : cgroup_folders(mount, entry.path)) {
          tighten(cpus_from_cfs(read_text(folder / "cpu.cfs_quota_us"), read_text(folder / "cpu.cfs_period_us")));
        }
      }
    }
  }
  return limit;
}

unsigned affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) != 0) return std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max(1, CPU_COUNT(&set)));
}

}  // namespace

unsigned available_cpus() {
  unsigned cpus = affinity_cpus();
  if (const auto quota = cgroup_limit()) cpus = std::min(cpus, *quota);
  return std::max(1u, cpus);
}

}  // namespace mcswarm
