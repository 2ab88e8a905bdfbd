#include "campaign/case_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/error.hpp"
#include "io/run_folder.hpp"

namespace superdem {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::optional<json> read_json_quietly(const std::string& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return std::nullopt;  // being rewritten, or damaged: no information
  }
}

/// The tail of a file (at most `bytes`), starting at a line boundary.
std::string file_tail(const std::string& file, std::size_t bytes) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff start = size > static_cast<std::streamoff>(bytes) ? size - static_cast<std::streamoff>(bytes) : 0;
  in.seekg(start);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  if (start > 0) {
    const std::size_t nl = text.find('\n');
    text = nl == std::string::npos ? "" : text.substr(nl + 1);
  }
  return text;
}

template <class T>
std::optional<T> number_field(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<T>();
}

}  // namespace

std::string state_name(CaseState state) {
  switch (state) {
    case CaseState::pending: return "pending";
    case CaseState::running: return "running";
    case CaseState::interrupted: return "interrupted";
    case CaseState::failed: return "failed";
    case CaseState::finished: return "finished";
  }
  return "pending";
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  {
    std::ofstream f(partial);
    f << text;
    if (!f) throw Error(partial, "cannot write");
  }
  fs::rename(partial, path);
}

std::vector<std::string> last_lines(const std::string& file, std::size_t n) {
  std::istringstream in(file_tail(file, 64 * 1024));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  if (lines.size() > n) lines.erase(lines.begin(), lines.end() - static_cast<std::ptrdiff_t>(n));
  return lines;
}

CaseProgress read_case_progress(const std::string& folder) {
  CaseProgress p;
  const RunFolder run(folder);
  if (const auto j = read_json_quietly(run.file("progress.json")); j && j->is_object()) {
    p.from_progress_file = true;
    if (auto it = j->find("phase"); it != j->end() && it->is_string()) p.phase = it->get<std::string>();
    p.step = number_field<std::int64_t>(*j, "step");
    p.time = number_field<double>(*j, "time");
    p.fraction = number_field<double>(*j, "fraction");
    p.steps_per_second = number_field<double>(*j, "steps_per_second");
    p.updated = number_field<double>(*j, "updated");
  } else {
    // No progress file (a `run` older than it, or not written yet): the log's last data line
    // gives the step and the simulated time (its first two columns).
    std::istringstream in(file_tail(run.file("log.txt"), 4096));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream f(line);
      std::int64_t step;
      double time;
      if (f >> step >> time) {
        p.step = step;
        p.time = time;
      }
    }
    if (p.step) p.phase = "run";
  }
  // A plain run (no protocol) ends at `steps`: that gives the fraction and the end time.
  if (const auto c = read_json_quietly(run.file("case.json")); c && c->is_object() && !c->contains("protocol")) {
    const auto steps = number_field<std::int64_t>(*c, "steps");
    const auto dt = number_field<double>(*c, "dt");
    if (steps && dt) p.end_time = static_cast<double>(*steps) * *dt;
    if (steps && *steps > 0 && p.step && !p.fraction)
      p.fraction = std::min(1.0, static_cast<double>(*p.step) / static_cast<double>(*steps));
  }
  if (p.fraction) p.fraction = std::clamp(*p.fraction, 0.0, 1.0);
  return p;
}

std::optional<double> eta_seconds(const CaseProgress& p) {
  if (!p.fraction || !p.step || !p.steps_per_second || *p.fraction <= 0.0 || *p.steps_per_second <= 0.0)
    return std::nullopt;
  const double remaining_steps = static_cast<double>(*p.step) * (1.0 - *p.fraction) / *p.fraction;
  return remaining_steps / *p.steps_per_second;
}

std::optional<CaseLock> CaseLock::try_acquire(const std::string& folder) {
  fs::create_directories(folder);
  const std::string file = folder + "/lock";
  // O_CLOEXEC: only the case process this lock is handed to inherits it (the launcher clears
  // the flag in that child), never any other child of the runner.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(file, std::string("cannot open the lock file: ") + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) return std::nullopt;
    throw Error(file, std::string("cannot lock: ") + std::strerror(err));
  }
  return CaseLock(fd);
}

CaseLock& CaseLock::operator=(CaseLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

CaseLock::~CaseLock() {
  if (fd_ >= 0) ::close(fd_);
}

void CaseLock::write_pid(pid_t pid) const {
  const std::string text = fmt::format("{}\n", pid);
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw Error("lock", std::string("cannot write the pid: ") + std::strerror(errno));
}

std::optional<long> lock_holder(const std::string& folder) {
  const std::string file = folder + "/lock";
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::optional<long> holder;
  if (::flock(fd, LOCK_SH | LOCK_NB) == 0) {
    ::flock(fd, LOCK_UN);
  } else {
    char buffer[32] = {};
    const ssize_t n = ::pread(fd, buffer, sizeof(buffer) - 1, 0);
    holder = n > 0 ? std::strtol(buffer, nullptr, 10) : 0;
  }
  ::close(fd);
  return holder;
}

CaseStatus case_status(const std::string& folder) {
  CaseStatus s;
  const RunFolder run(folder);
  if (!fs::exists(folder)) return s;
  const std::vector<std::string> checkpoints = run.checkpoints();
  if (!checkpoints.empty()) {
    const std::string name = fs::path(checkpoints.front()).stem().string();  // checkpoint_<step>
    s.checkpoint_step = std::stoll(name.substr(name.find('_') + 1));
  }
  s.progress = read_case_progress(folder);
  if (const auto pid = lock_holder(folder)) {
    s.state = CaseState::running;
    s.pid = *pid;
    return s;
  }
  if (fs::exists(run.file("result.json"))) {
    s.state = CaseState::finished;
    s.progress.fraction = 1.0;
    return s;
  }
  const auto attempt = read_json_quietly(run.file("attempt.json"));
  if (attempt && attempt->is_object()) {
    s.detail = attempt->value("detail", std::string());
    if (attempt->value("state", std::string()) == "failed") {
      s.state = CaseState::failed;
      return s;
    }
  }
  if (!checkpoints.empty() || fs::exists(run.file("log.txt")) || attempt) s.state = CaseState::interrupted;
  return s;
}

}  // namespace superdem
