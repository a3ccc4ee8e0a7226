// How many CPUs this process may actually use, for the default number of worker threads.
//
// std::thread::hardware_concurrency() counts the machine's CPUs, which overcommits whenever the
// process is confined: by CPU affinity (taskset, a batch scheduler's cpuset) or by a cgroup CPU
// quota (docker --cpus, Kubernetes limits, systemd CPUQuota). The usable count is the smallest of
//
//   * the CPUs in the affinity mask (sched_getaffinity),
//   * the cgroup v2 quota: cpu.max "QUOTA PERIOD" of the process's cgroup and of each of its
//     ancestors ("max" = no limit), rounded up: 150000 100000 allows 2 threads,
//   * the cgroup v1 quota: cpu.cfs_quota_us / cpu.cfs_period_us of the cpu controller's cgroup
//     (a quota of -1 = no limit), rounded up,
//
// and at least 1. The parsing is split into pure functions of the files' text so it can be tested
// without a confined machine.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mcswarm {

/// The number of CPUs this process can use (see above); at least 1.
[[nodiscard]] unsigned available_cpus();

namespace cpu_count_detail {

/// CPUs allowed by a cgroup v2 `cpu.max` text ("max 100000", "250000 100000"); nothing if unlimited
/// or unreadable.
[[nodiscard]] std::optional<unsigned> cpus_from_cpu_max(std::string_view text);
/// CPUs allowed by cgroup v1 cfs_quota_us and cfs_period_us texts; nothing if unlimited (-1).
[[nodiscard]] std::optional<unsigned> cpus_from_cfs(std::string_view quota_text, std::string_view period_text);

/// One line of /proc/self/cgroup: hierarchy id, controllers (empty for v2) and path.
struct CgroupEntry {
  std::string controllers;  ///< "cpu,cpuacct" (v1) or "" (v2's single hierarchy)
  std::string path;         ///< e.g. "/user.slice/session-1.scope"
};
[[nodiscard]] std::vector<CgroupEntry> parse_proc_cgroup(std::string_view text);

/// One cgroup mount of /proc/self/mountinfo: where it is mounted, its root within the hierarchy,
/// whether it is cgroup2, and its super options (the v1 controllers, e.g. "rw,cpu,cpuacct").
struct CgroupMount {
  std::string root;
  std::string mount_point;
  bool version2 = false;
  std::string options;
};
[[nodiscard]] std::vector<CgroupMount> parse_cgroup_mounts(std::string_view mountinfo);

}  // namespace cpu_count_detail
}  // namespace mcswarm
