// passiveOmpWaitByDefault (app/omp_wait_policy.h): the program runs again with
// OMP_WAIT_POLICY=PASSIVE, as the same process with the same arguments, and the OpenMP
// runtime takes the policy; a policy the environment sets is left alone.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <regex>
#include <string>

namespace {

struct Output
{
  std::string out; ///< stdout and stderr
  int status = -1;
};

Output
run(const std::string& command)
{
  Output r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr)
    return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0)
    r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::string kProbe = OMP_WAIT_POLICY_PROBE;
// An environment that says nothing of how idle threads wait.
const std::string kClean = "env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT -u KMP_BLOCKTIME";

std::size_t
count(const std::string& text, const std::string& what)
{
  std::size_t n = 0;
  for (auto i = text.find(what); i != std::string::npos; i = text.find(what, i + 1))
    ++n;
  return n;
}

// How long the runtime's idle threads spin before they sleep, as it displays it:
// GOMP_SPINCOUNT (GCC's libgomp: 300000 by default, 0 when passive) or KMP_BLOCKTIME
// (LLVM's libomp, the sanitizer build: 200 ms by default, 0 when passive); "" if
// neither is shown.
std::string
spinSetting(const std::string& out)
{
  std::smatch m;
  if (std::regex_search(
          out, m, std::regex("(GOMP_SPINCOUNT|KMP_BLOCKTIME) *= *'([^']*)'")))
    return m[2];
  return "";
}

// The shell prints its pid and execs the probe: the probe's pid must be the same.
const std::string kShell = " sh -c 'echo shell pid=$$; exec \"$0\" \"$@\"' ";

} // namespace

TEST(OmpWaitPolicy, UnsetBecomesPassiveInTheSameProcessWithTheSameArguments)
{
  const Output r = run(kClean + kShell + kProbe + " one 'two words' ''");
  ASSERT_EQ(r.status, 7) << r.out;
  EXPECT_EQ(count(r.out, "main pid="), 1u) << "main ran to its end once:\n" << r.out;
  std::smatch shell, probe;
  ASSERT_TRUE(std::regex_search(r.out, shell, std::regex("shell pid=([0-9]+)")));
  ASSERT_TRUE(std::regex_search(r.out, probe, std::regex("main pid=([0-9]+)")));
  EXPECT_EQ(shell[1], probe[1]) << r.out;
  EXPECT_NE(r.out.find("arg[1]=one\narg[2]=two words\narg[3]=\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("env OMP_WAIT_POLICY=PASSIVE"), std::string::npos) << r.out;
  // What the OpenMP runtime itself read when it was loaded: no spinning.
  EXPECT_TRUE(std::regex_search(r.out, std::regex("OMP_WAIT_POLICY *= *'PASSIVE'")))
      << r.out;
  EXPECT_EQ(spinSetting(r.out), "0") << r.out;
}

TEST(OmpWaitPolicy, UnderValgrindTheRuntimesDefaultStays)
{
  // valgrind's preload named, not loaded (ld.so only warns): no exec, so the runtime
  // keeps its default, which spins (the check above can tell the two apart).
  const Output r = run(kClean + " LD_PRELOAD=/nonexistent/vgpreload_core.so " + kProbe);
  ASSERT_EQ(r.status, 7) << r.out;
  EXPECT_NE(r.out.find("env OMP_WAIT_POLICY=(unset)"), std::string::npos) << r.out;
  const std::string spin = spinSetting(r.out);
  EXPECT_FALSE(spin.empty()) << r.out;
  EXPECT_NE(spin, "0") << r.out;
}

TEST(OmpWaitPolicy, APolicyTheEnvironmentSetsIsKept)
{
  const Output r = run(kClean + " OMP_WAIT_POLICY=ACTIVE" + kShell + kProbe);
  ASSERT_EQ(r.status, 7) << r.out;
  EXPECT_NE(r.out.find("env OMP_WAIT_POLICY=ACTIVE"), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("OMP_WAIT_POLICY *= *'ACTIVE'")))
      << r.out;
}

TEST(OmpWaitPolicy, ARuntimesOwnSpinSettingIsKept)
{
  // libgomp's spin count (LLVM's libomp ignores it and keeps its own default).
  const Output r = run(kClean + " GOMP_SPINCOUNT=12345" + kShell + kProbe);
  ASSERT_EQ(r.status, 7) << r.out;
  EXPECT_NE(r.out.find("env OMP_WAIT_POLICY=(unset)"), std::string::npos) << r.out;
  if (r.out.find("GOMP_SPINCOUNT") != std::string::npos) {
    EXPECT_EQ(spinSetting(r.out), "12345") << r.out;
  }
}
