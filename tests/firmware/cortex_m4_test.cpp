// The exported C on a Cortex-M4F: cross-compiled with arm-none-eabi-gcc
// (strict C99 flags), run under qemu-system-arm -M mps2-an386 with the
// harness of tests/firmware/target/ (semihosting), compared bit for bit with
// the host; the float entry point's object code checked for double helpers.
// Skipped, saying why, where the toolchain or QEMU is missing (CI installs them).
#include <gtest/gtest.h>

#include "firmware_test_support.hpp"

namespace {

using namespace fwtest;

const std::string arm_cpu = "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16";

#define REQUIRE_ARM_TOOLS()                                                                              \
  do {                                                                                                   \
    if (std::string(RESOTHERM_ARM_CC).empty() || std::string(RESOTHERM_ARM_OBJDUMP).empty())             \
      GTEST_SKIP() << "arm-none-eabi-gcc/objdump not found at configure time (apt-get install gcc-arm-none-eabi " \
                      "libnewlib-arm-none-eabi)";                                                        \
  } while (0)
#define REQUIRE_QEMU()                                                                                   \
  do {                                                                                                   \
    REQUIRE_ARM_TOOLS();                                                                                 \
    if (std::string(RESOTHERM_QEMU_ARM).empty())                                                         \
      GTEST_SKIP() << "qemu-system-arm not found at configure time (apt-get install qemu-system-arm)";  \
  } while (0)

// The exported C compiled for the target with the strict flags, as firmware would.
bool arm_compile_model(const std::string& dir) {
  std::string log;
  const std::string cmd = std::string(RESOTHERM_ARM_CC) + " " + strict_c_flags() + " -Wdouble-promotion -Wfloat-conversion " + arm_cpu +
                          " -O2 -ffp-contract=off -ffunction-sections -c " + q(dir + "/rtm.c") + " -o " +
                          q(dir + "/rtm_arm.o") + " 2>&1";
  if (run(cmd, &log) != 0) {
    ADD_FAILURE() << "arm build of the exported C failed:\n" << log;
    return false;
  }
  return true;
}

// Harness + start-up + model, linked for the mps2-an386 memory map, run in QEMU.
std::string qemu_run(const std::string& dir) {
  const std::string cc = RESOTHERM_ARM_CC, t = target_dir();
  const std::string common = cc + " " + arm_cpu + " -O2 -ffunction-sections -fno-tree-loop-distribute-patterns -Wall -Wextra -Werror ";
  std::string log;
  const std::string build =
      common + "-std=c99 -I" + q(dir) + " -c " + q(t + "/harness_main.c") + " -o " + q(dir + "/harness_arm.o") + " 2>&1 && " +
      common + "-std=gnu99 -c " + q(t + "/startup.c") + " -o " + q(dir + "/startup_arm.o") + " 2>&1 && " + cc + " " + arm_cpu +
      " -nostdlib -nostartfiles -T " + q(t + "/mps2_an386.ld") + " -Wl,--gc-sections " + q(dir + "/startup_arm.o") + " " +
      q(dir + "/harness_arm.o") + " " + q(dir + "/rtm_arm.o") + " -lgcc -o " + q(dir + "/harness.elf") + " 2>&1";
  if (run(build, &log) != 0) {
    ADD_FAILURE() << "arm harness build failed:\n" << log;
    return "";
  }
  // Semihosting output into a file of its own, apart from QEMU's console.
  const std::string out = dir + "/qemu_semihosting.txt";
  const std::string cmd = "timeout 300 " + std::string(RESOTHERM_QEMU_ARM) +
                          " -M mps2-an386 -nographic -monitor none -serial none -chardev file,id=sh,path=" + q(out) +
                          " -semihosting-config enable=on,target=native,chardev=sh -kernel " + q(dir + "/harness.elf") +
                          " 2>&1";
  if (run(cmd, &log) != 0) ADD_FAILURE() << "qemu run failed:\n" << log;
  return read_file(out);
}

// The disassembly of one function of rtm_arm.o (-ffunction-sections).
std::string disassembly(const std::string& dir, const std::string& fn) {
  std::string text;
  run(std::string(RESOTHERM_ARM_OBJDUMP) + " -dr -j .text." + fn + " " + q(dir + "/rtm_arm.o") + " 2>&1", &text);
  return text;
}

// Mnemonics of the instructions of a disassembly, literal-pool words
// (.word) and padding (nop after the return) left out: the path as executed
// when the function is straight-line.
std::vector<std::string> mnemonics(const std::string& disasm) {
  // Instruction lines look like "   c:\tee60 7a27 \tvmul.f32\ts15, s0, s15".
  std::vector<std::string> out;
  std::istringstream in(disasm);
  for (std::string line; std::getline(in, line);) {
    if (line.size() < 6 || line[0] != ' ' || line.find(":\t") == std::string::npos) continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string field; std::getline(ls, field, '\t');) f.push_back(field);
    if (f.size() < 3 || f[2].rfind(".word", 0) == 0) continue;
    out.push_back(f[2] + (f.size() > 3 ? " " + f[3] : ""));
    if (out.back().rfind("bx lr", 0) == 0) break;
  }
  return out;
}

std::size_t instructions(const std::string& disasm) { return mnemonics(disasm).size(); }

bool calls_double_helper(const std::string& disasm) {
  for (const char* h : {"__aeabi_d", "__aeabi_f2d", "__aeabi_i2d", "df3", "__extendsfdf2", "__truncdfsf2", "df2"})
    if (disasm.find(h) != std::string::npos) return true;
  return false;
}

TEST(CortexM4, ExportedCCompilesStrictWithArmGcc) {
  REQUIRE_ARM_TOOLS();
  ExportModel none;
  none.kind = ThermometerKind::none;
  none.freq_ref_hz = 4100.0;
  none.bias_coefficients = {1.0, 2.0};
  none.rate_term = RateTerm{1.0, 10.0};
  none.range_min = 4099.0;
  none.range_max = 4101.0;
  ExportModel empty = paper_gyro();
  empty.bias_coefficients.clear();
  int i = 0;
  for (const ExportModel& m : {paper_gyro(), five_khz_negative_k(), sensor_with_everything(), none, empty}) {
    const std::string dir = scratch("arm_strict_" + std::to_string(i++));
    export_into(dir, m, make_cases(m, make_float_program(m), 2, 1));
    EXPECT_TRUE(arm_compile_model(dir)) << "model " << i;
  }
}

TEST(CortexM4, FloatEntryPointsCallNoDoubleHelper) {
  REQUIRE_ARM_TOOLS();
  const std::string dir = scratch("arm_helpers");
  const ExportModel m = sensor_with_everything();
  export_into(dir, m, make_cases(m, make_float_program(m), 2, 1));
  ASSERT_TRUE(arm_compile_model(dir));
  for (const char* fn : {"rtm_compensate_sensor_f32", "rtm_compensate_sensor_step_f32", "rtm_state_init_f32",
                         "rtm_in_range_sensor_f32"}) {
    const std::string d = disassembly(dir, fn);
    ASSERT_GT(instructions(d), 2u) << fn << ":\n" << d;
    EXPECT_FALSE(calls_double_helper(d)) << fn << ":\n" << d;
  }
  EXPECT_NE(disassembly(dir, "rtm_compensate_sensor_f32").find("vdiv.f32"), std::string::npos);  // the FPU does it
  // The check can fail: the double path on this FPU-less-for-double core calls them.
  EXPECT_TRUE(calls_double_helper(disassembly(dir, "rtm_compensate_sensor_f64")));

  const std::string pdir = scratch("arm_helpers_paper");
  export_into(pdir, paper_gyro(), make_cases(paper_gyro(), make_float_program(paper_gyro()), 2, 1));
  ASSERT_TRUE(arm_compile_model(pdir));
  const std::string d = disassembly(pdir, "rtm_compensate_f32");
  EXPECT_FALSE(calls_double_helper(d)) << d;
  const auto ops = mnemonics(d);
  ASSERT_FALSE(ops.empty());
  EXPECT_EQ(ops.back(), "bx lr");
  for (std::size_t i = 0; i + 1 < ops.size(); ++i)
    EXPECT_NE(ops[i][0], 'b') << "straight-line code expected, found " << ops[i] << ":\n" << d;
  std::printf("[measured] paper gyro rtm_compensate_f32 on Cortex-M4F: %zu instructions (straight line, incl. bx lr)\n%s",
              instructions(d), d.c_str());
}

struct TargetCase {
  const char* name;
  ExportModel model;
  bool trajectory;
};

TEST(CortexM4, QemuMatchesHostBitForBit) {
  REQUIRE_QEMU();
  for (const TargetCase& tc : {TargetCase{"qemu_paper", paper_gyro(), false}, TargetCase{"qemu_five_khz", five_khz_negative_k(), false},
                               TargetCase{"qemu_sensor_sf_rate", sensor_with_everything(), true}}) {
    const std::string dir = scratch(tc.name);
    const FloatProgram p = make_float_program(tc.model);
    const Cases c = make_cases(tc.model, p, 3000, 5, tc.trajectory);
    export_into(dir, tc.model, c);
    ASSERT_TRUE(arm_compile_model(dir));
    const std::string host = host_build_and_run(dir);
    const std::string target = qemu_run(dir);
    const bool step = tc.model.rate_term.has_value();
    const auto hrows = parse_rows(host, step), trows = parse_rows(target, step);
    ASSERT_EQ(trows.size(), c.in64.size()) << tc.name << ": target output incomplete:\n" << target.substr(0, 400);
    ASSERT_EQ(hrows.size(), trows.size());
    EXPECT_EQ(host, target) << tc.name;  // every bit of every result
    double worst32 = 0.0;
    for (std::size_t i = 0; i < trows.size(); ++i) {
      EXPECT_EQ(trows[i].f64, compensate_f64(tc.model, c.in64[i], c.rate[i])) << tc.name << " case " << i;
      if (trows[i].in64) worst32 = std::max(worst32, std::fabs(static_cast<double>(trows[i].f32) - trows[i].f64));
    }
    EXPECT_LE(worst32, 0.01) << tc.name;
    std::printf("[measured] %s on Cortex-M4 (QEMU): f32 max |f32 - f64| in range %.3g; %zu results identical to the host\n",
                tc.name, worst32, trows.size());
  }
}

}  // namespace
