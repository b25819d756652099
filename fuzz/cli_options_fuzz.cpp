// libFuzzer target: the command line. The input bytes are the arguments, one
// per line ('\n'; an empty line is an empty argument), after "resotherm".
// The whole CLI11 app (apps/resotherm/cli.cpp, every subcommand) is built
// and parsed in-process, and the chosen command is run in a sandbox folder
// holding small valid files under the names the documented examples use
// (chamber.csv, model.json, run.csv, run_comp.csv; stdin is a run log).
//
// Allowed outcomes: exit 0, or CLI::ParseError / UsageError / RequestError
// (exit 2), io::DataError / firmware::ExportError (exit 1). A finding (the
// run aborts, so libFuzzer keeps the input as crash-*):
//   - any other exception, a crash, a sanitizer report, a call to exit();
//   - a non-zero exit that changed one of the sandbox's files;
//   - a non-finite number ("nan", "inf") in what the command printed or in
//     a CSV cell it wrote.
// Not run (parsed only), so that nothing escapes the sandbox or runs for
// minutes: an argument with '/' or "..", `demo`, and `simulate` beyond
// 2e4 samples. Seeds: fuzz/corpus/cli_options_fuzz/ (every example of the
// help texts, README.md and docs/).
#include <fcntl.h>
#include <sanitizer/common_interface_defs.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../apps/resotherm/cli.hpp"
#include "resotherm/error.hpp"
#include "resotherm/firmware/export_model.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace fs = std::filesystem;

namespace {

fs::path g_root;     // mkdtemp folder: stdin.csv, stdout capture, work/
fs::path g_sandbox;  // g_root/work: the run's working directory
std::map<std::string, std::string> g_baseline;  // the sandbox's files and their contents
int g_saved_err = 2;
int g_devnull = -1;
int g_stdin = -1;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

[[noreturn]] void finding(const std::string& what) {
  dup2(g_saved_err, 2);
  dprintf(g_saved_err, "cli_options_fuzz: FINDING: %s\n", what.c_str());
  std::abort();
}

void terminate_handler() {
  dup2(g_saved_err, 2);  // so that the uncaught exception's message is seen
  std::abort();
}

int run_in_sandbox(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"resotherm"};
  for (const auto& a : args) argv.push_back(a.c_str());
  const int old_cwd = open(".", O_RDONLY | O_DIRECTORY);
  if (chdir(g_sandbox.c_str()) != 0) std::abort();
  const int status = resotherm::app::run_cli(static_cast<int>(argv.size()), argv.data());
  if (fchdir(old_cwd) != 0) std::abort();
  close(old_cwd);
  return status;
}

bool is_non_finite_token(std::string t) {
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
  return t == "nan" || t == "inf" || t == "infinity" || t == "nan(ind)";
}

// The first token of text that reads as a non-finite number and is not one of
// the arguments (a column name echoed back), or "".
std::string non_finite_in(const std::string& text, const std::vector<std::string>& args) {
  std::string token;
  auto check = [&]() -> bool {
    if (token.empty() || !is_non_finite_token(token)) return false;
    for (const auto& a : args)
      if (a.find(token) != std::string::npos) return false;
    return true;
  };
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c)) || std::string_view(",;:=()[]{}\"'|").find(c) != std::string_view::npos) {
      if (check()) return token;
      token.clear();
    } else {
      token += c;
    }
  }
  return check() ? token : std::string();
}

void snapshot_sandbox() {
  g_baseline.clear();
  for (const auto& e : fs::directory_iterator(g_sandbox)) g_baseline[e.path().filename().string()] = slurp(e.path());
}

int run_setup(const std::vector<std::string>& args) {
  const int status = run_in_sandbox(args);
  if (status != 0) {
    dprintf(g_saved_err, "cli_options_fuzz: setup command failed (%d):", status);
    for (const auto& a : args) dprintf(g_saved_err, " %s", a.c_str());
    dprintf(g_saved_err, "\n");
    std::abort();
  }
  return status;
}

void cleanup() {
  std::error_code ec;
  if (!g_root.empty()) fs::remove_all(g_root, ec);
}

// Options that would make the run leave the sandbox or take minutes.
bool runnable(CLI::App& app, const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a.find('/') != std::string::npos || a.find("..") != std::string::npos) return false;
  if (app.got_subcommand("demo")) return false;
  if (app.got_subcommand("simulate")) {
    CLI::App* sim = app.get_subcommand("simulate");
    if (sim->get_option("--list")->count() > 0) return true;
    const auto* d = sim->get_option("--duration");
    const auto* r = sim->get_option("--rate-hz");
    if (d->count() == 0) return false;  // the scenario's duration: hours
    const double rate = r->count() > 0 ? r->as<double>() : 10.0;  // the scenarios' fastest
    if (!(d->as<double>() * rate <= 2e4)) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_saved_err = dup(2);
  __sanitizer_set_report_fd(reinterpret_cast<void*>(static_cast<intptr_t>(g_saved_err)));
  std::set_terminate(terminate_handler);
  std::string templ = (fs::temp_directory_path() / "resotherm-cli-fuzz-XXXXXX").string();
  if (!mkdtemp(templ.data())) std::abort();
  g_root = templ;
  g_sandbox = g_root / "work";
  fs::create_directory(g_sandbox);
  std::atexit(cleanup);
  g_devnull = open("/dev/null", O_RDWR);
  // stdout: a capture file outside the sandbox, read after each run.
  const int out = open((g_root / "stdout").c_str(), O_RDWR | O_CREAT | O_TRUNC, 0600);
  if (out < 0 || dup2(out, 1) < 0) std::abort();
  close(out);
  dup2(g_devnull, 2);
  // The example files, made by the command itself.
  run_setup({"simulate", "--scenario", "paper-chamber", "--rate-hz", "0.05", "--out", "chamber.csv"});
  run_setup({"calibrate", "--input", "chamber.csv", "--out", "model.json"});
  run_setup({"simulate", "--scenario", "paper-static", "--duration", "600", "--rate-hz", "1", "--out", "run.csv"});
  run_setup({"compensate", "--model", "model.json", "--input", "run.csv", "--out", "run_comp.csv"});
  dup2(g_saved_err, 2);
  fs::copy_file(g_sandbox / "run.csv", g_root / "stdin.csv");
  g_stdin = open((g_root / "stdin.csv").c_str(), O_RDONLY);
  snapshot_sandbox();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 1024) return -1;
  std::vector<std::string> args(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      if (args.size() == 64) return -1;
      args.emplace_back();
    } else {
      args.back() += static_cast<char>(data[i]);
    }
  }
  if (size == 0) args.clear();

  // Parse only, to decide whether to run (the callbacks just set `run`).
  {
    CLI::App app{"", "resotherm"};
    resotherm::app::Runner run;
    resotherm::app::add_all_commands(app, run);
    std::vector<const char*> argv{"resotherm"};
    for (const auto& a : args) argv.push_back(a.c_str());
    bool parsed = false;
    dup2(g_devnull, 2);
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
      parsed = true;
    } catch (const CLI::ParseError&) {
    } catch (const std::exception& e) {
      finding(std::string("parse threw ") + typeid(e).name() + ": " + e.what());
    }
    dup2(g_saved_err, 2);
    if (!parsed || !runnable(app, args)) return 0;
  }

  // Run: stdin a run log, stdout captured, stderr silenced.
  lseek(g_stdin, 0, SEEK_SET);
  dup2(g_stdin, 0);
  std::clearerr(stdin);
  std::clearerr(stdout);
  std::fflush(stdout);
  if (ftruncate(1, 0) != 0 || lseek(1, 0, SEEK_SET) != 0) std::abort();
  dup2(g_devnull, 2);
  int status = -1;
  try {
    CLI::App app{"", "resotherm"};
    resotherm::app::Runner run;
    resotherm::app::add_all_commands(app, run);
    std::vector<const char*> argv{"resotherm"};
    for (const auto& a : args) argv.push_back(a.c_str());
    const int old_cwd = open(".", O_RDONLY | O_DIRECTORY);
    if (chdir(g_sandbox.c_str()) != 0) std::abort();
    try {
      app.parse(static_cast<int>(argv.size()), argv.data());
      status = run ? run() : 2;
      resotherm::io::finish_stdout();
    } catch (const resotherm::RequestError&) {  // UsageError too
      status = 2;
    } catch (const resotherm::DataError&) {  // firmware::ExportError and db::StoreError too
      status = 1;
    } catch (const std::exception& e) {
      if (fchdir(old_cwd) != 0) std::abort();
      finding(std::string("uncaught ") + typeid(e).name() + ": " + e.what());
    }
    if (fchdir(old_cwd) != 0) std::abort();
    close(old_cwd);
  } catch (const CLI::ParseError&) {
    finding("the second parse failed");
  }
  std::cout.flush();
  std::fflush(stdout);
  dup2(g_saved_err, 2);

  // What it printed: no non-finite number.
  {
    std::string printed(static_cast<size_t>(std::max<off_t>(0, lseek(1, 0, SEEK_END))), '\0');
    if (pread(1, printed.data(), printed.size(), 0) < 0) std::abort();
    if (const std::string t = non_finite_in(printed, args); !t.empty()) finding("printed '" + t + "'");
  }
  // The sandbox: what changed, new files; restore it.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(g_sandbox)) {
    const std::string name = e.path().filename().string();
    auto base = g_baseline.find(name);
    if (base != g_baseline.end()) {
      const std::string now = fs::is_regular_file(e.path(), ec) ? slurp(e.path()) : std::string("<not a file>");
      if (now != base->second) {
        if (status != 0) finding("exit " + std::to_string(status) + " but " + name + " changed");
        fs::remove_all(e.path(), ec);
        std::ofstream(g_sandbox / name, std::ios::binary) << base->second;
      }
      continue;
    }
    if (status == 0 && fs::is_regular_file(e.path(), ec) && e.path().extension() == ".csv") {
      std::string text = slurp(e.path());
      const auto nl = text.find('\n');
      if (nl != std::string::npos)
        if (const std::string t = non_finite_in(text.substr(nl + 1), args); !t.empty())
          finding("wrote '" + t + "' in " + name);
    }
    fs::remove_all(e.path(), ec);
  }
  for (const auto& [name, contents] : g_baseline)
    if (!fs::exists(g_sandbox / name, ec)) {
      if (status != 0) finding("exit " + std::to_string(status) + " but " + name + " was removed");
      std::ofstream(g_sandbox / name, std::ios::binary) << contents;
    }
  return 0;
}
