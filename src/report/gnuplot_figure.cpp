#include "resotherm/report/gnuplot_figure.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>

#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"

namespace resotherm::report {

namespace fs = std::filesystem;

std::string data_file_name(const std::string& figure, const std::string& set) {
  return figure + "_" + set + ".dat";
}

std::string gnuplot_line(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  if (!out.empty() && out.back() == '\\') out += ' ';
  return out;
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : gnuplot_line(text)) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

std::string gnuplot_script(const Figure& figure, const RenderOptions& options) {
  std::string s;
  s += "# " + gnuplot_line(figure.caption) + "\n";
  s += "# Redraw: gnuplot " + figure.name + ".gp";
  if (!figure.data.empty()) {
    s += "  (data: ";
    for (std::size_t i = 0; i < figure.data.size(); ++i)
      s += (i ? ", " : "") + data_file_name(figure.name, figure.data[i].name);
    s += ")";
  }
  s += "\n";
  s += "set terminal svg size " + std::to_string(figure.width_px) + "," + std::to_string(figure.height_px) +
       " fixed enhanced font " + gnuplot_quote(figure.font.empty() ? options.font : figure.font) + " background '#ffffff'\n";
  s += "set output " + gnuplot_quote(figure.name + ".svg") + "\n";
  s += "set encoding utf8\n";
  s += figure.body;
  if (!s.empty() && s.back() != '\n') s += '\n';
  s += "unset output\n";
  return s;
}

namespace {

std::string data_text(const DataSet& set) {
  const std::size_t rows = set.rows();
  for (const auto& column : set.values)
    if (column.size() != rows)
      throw io::DataError(fmt::format("figure data set '{}': columns differ in length", set.name));
  std::string out = "#";
  for (const auto& name : set.columns) out += " " + name;
  out += "\n";
  out.reserve(out.size() + rows * set.values.size() * 12);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < set.values.size(); ++c) {
      if (c) out += ' ';
      io::append_number(out, set.values[c][r]);
    }
    out += '\n';
  }
  return out;
}

// gnuplot's messages span lines (the offending command, a caret, the
// message, warnings before it): joined into one line, carets dropped.
std::string one_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t^");
    if (first == std::string::npos) continue;
    out += (out.empty() ? "" : "; ") + line.substr(first);
  }
  if (out.size() > 400) out = out.substr(0, 400) + "...";
  return out.empty() ? "no message" : out;
}

struct Child {
  pid_t pid = -1;
  fs::path log;
};

// Runs `gnuplot SCRIPT` in `dir` with stderr to a log file.
Child spawn_gnuplot(const std::string& program, const fs::path& dir, const std::string& script) {
  Child child;
  child.log = dir / (script + ".log");
  const std::string dir_s = dir.string();
  const std::string log_s = child.log.string();
  const pid_t parent = ::getpid();
  child.pid = ::fork();
  if (child.pid < 0) throw io::DataError(fmt::format("cannot start gnuplot: {}", std::strerror(errno)));
  if (child.pid == 0) {
    // Child: only async-signal-safe calls until exec. It dies with resotherm
    // (killed, it left gnuplots writing into the folder).
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) ::_exit(126);
    if (::chdir(dir_s.c_str()) != 0) ::_exit(126);
    int log_fd = ::open(log_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int null_fd = ::open("/dev/null", O_RDWR);
    if (log_fd >= 0) ::dup2(log_fd, 2);
    if (null_fd >= 0) {
      ::dup2(null_fd, 0);
      ::dup2(null_fd, 1);
    }
    ::execlp(program.c_str(), program.c_str(), script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);  // exec failed: no gnuplot on PATH
  }
  return child;
}

}  // namespace

std::vector<RenderedFigure> render_figures(const std::vector<Figure>& figures, const fs::path& dir,
                                           const RenderOptions& options) {
  std::vector<RenderedFigure> rendered;
  for (const auto& figure : figures) {
    RenderedFigure r;
    for (const auto& set : figure.data) {
      r.data.push_back(dir / data_file_name(figure.name, set.name));
      io::write_text_file(r.data.back().string(), data_text(set));
    }
    r.script = dir / (figure.name + ".gp");
    io::write_text_file(r.script.string(), gnuplot_script(figure, options));
    r.svg = dir / (figure.name + ".svg");
    fs::remove(r.svg);
    rendered.push_back(std::move(r));
  }

  std::vector<Child> children;
  for (const auto& r : rendered) children.push_back(spawn_gnuplot(options.gnuplot, dir, r.script.filename().string()));

  std::string failure;
  for (std::size_t i = 0; i < children.size(); ++i) {
    int status = 0;
    while (::waitpid(children[i].pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::ifstream log_in(children[i].log);
    std::stringstream log;
    log << log_in.rdbuf();
    log_in.close();
    fs::remove(children[i].log);
    if (!failure.empty()) continue;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 127)
      failure =
          fmt::format("cannot run '{}': gnuplot is not installed (Debian: apt-get install gnuplot-nox, or make deps)",
                      options.gnuplot);
    else if (code != 0)
      failure = fmt::format("gnuplot failed on {}: {}", rendered[i].script.string(), one_line(log.str()));
    else if (!fs::exists(rendered[i].svg) || fs::file_size(rendered[i].svg) == 0)
      failure = fmt::format("gnuplot wrote no figure for {}: {}", rendered[i].script.string(), one_line(log.str()));
  }
  if (!failure.empty()) throw io::DataError(failure);
  return rendered;
}

}  // namespace resotherm::report
