// Tests of core/cpu_count.hpp: the usable CPUs from affinity and cgroup quotas.
#include "mcswarm/core/cpu_count.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <thread>

namespace mcswarm {
namespace {

using namespace cpu_count_detail;

TEST(CpuCount, CgroupV2QuotaRoundsUp) {
  EXPECT_EQ(cpus_from_cpu_max("max 100000\n"), std::nullopt);
  EXPECT_EQ(cpus_from_cpu_max("200000 100000\n"), 2u);
  EXPECT_EQ(cpus_from_cpu_max("150000 100000"), 2u);
  EXPECT_EQ(cpus_from_cpu_max("50000 100000"), 1u);
  EXPECT_EQ(cpus_from_cpu_max(""), std::nullopt);
  EXPECT_EQ(cpus_from_cpu_max("garbage"), std::nullopt);
}

TEST(CpuCount, CgroupV1QuotaRoundsUpAndMinusOneIsUnlimited) {
  EXPECT_EQ(cpus_from_cfs("-1\n", "100000\n"), std::nullopt);
  EXPECT_EQ(cpus_from_cfs("300000\n", "100000\n"), 3u);
  EXPECT_EQ(cpus_from_cfs("10000", "100000"), 1u);
  EXPECT_EQ(cpus_from_cfs("", "100000"), std::nullopt);
}

TEST(CpuCount, ProcSelfCgroupAndMountinfoAreParsed) {
  const auto entries = parse_proc_cgroup("12:cpu,cpuacct:/docker/abc\n0::/user.slice/x.scope\n");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].controllers, "cpu,cpuacct");
  EXPECT_EQ(entries[0].path, "/docker/abc");
  EXPECT_EQ(entries[1].controllers, "");
  EXPECT_EQ(entries[1].path, "/user.slice/x.scope");
  const auto mounts = parse_cgroup_mounts(
      "31 22 0:28 / /sys/fs/cgroup rw,relatime - tmpfs tmpfs rw,mode=755\n"
      "32 31 0:29 /docker/abc /sys/fs/cgroup/cpu,cpuacct rw,relatime shared:1 - cgroup cgroup rw,cpu,cpuacct\n"
      "41 31 0:38 / /sys/fs/cgroup/unified rw,relatime - cgroup2 cgroup2 rw\n");
  ASSERT_EQ(mounts.size(), 2u);
  EXPECT_EQ(mounts[0].root, "/docker/abc");
  EXPECT_EQ(mounts[0].mount_point, "/sys/fs/cgroup/cpu,cpuacct");
  EXPECT_FALSE(mounts[0].version2);
  EXPECT_EQ(mounts[0].options, "rw,cpu,cpuacct");
  EXPECT_TRUE(mounts[1].version2);
}

TEST(CpuCount, NeverMoreThanTheAffinityMask) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof(set), &set), 0);
  const unsigned cpus = available_cpus();
  EXPECT_GE(cpus, 1u);
  EXPECT_LE(cpus, static_cast<unsigned>(CPU_COUNT(&set)));
}

TEST(CpuCount, FollowsANarrowedAffinityMask) {
  cpu_set_t original;
  CPU_ZERO(&original);
  ASSERT_EQ(sched_getaffinity(0, sizeof(original), &original), 0);
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &original)) {
      CPU_SET(cpu, &one);
      break;
    }
  }
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
  const unsigned cpus = available_cpus();
  ASSERT_EQ(sched_setaffinity(0, sizeof(original), &original), 0);
  EXPECT_EQ(cpus, 1u);
}

}  // namespace
}  // namespace mcswarm
