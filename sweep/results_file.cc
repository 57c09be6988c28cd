#include "sweep/results_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>

#include "core/input_error.h"
#include "core/input_file.h"

namespace ihm::sweep {

std::string SweepIdOf(const TrialRecord& record) {
  const auto sweep = record.extra.find("sweep");
  if (sweep == record.extra.end() || !sweep->is_object()) return {};
  const auto id = sweep->find("id");
  return id != sweep->end() && id->is_string() ? id->get<std::string>() : std::string();
}

std::map<std::string, CompletedTrial> ReadCompletedTrials(const std::filesystem::path& file,
                                                          int* torn_line) {
  std::map<std::string, CompletedTrial> done;
  if (torn_line != nullptr) *torn_line = 0;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return done;
  RequireRegularFile(
      file, "trials",
      std::numeric_limits<std::uintmax_t>::max());  // a sweep's own, as large as it grew
  std::string text;
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file.string(), "", "cannot read");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::size_t start = 0, good_end = 0;
  int line_number = 0;
  while (start < text.size()) {
    const std::size_t newline = text.find('\n', start);
    const bool complete = newline != std::string::npos;
    const std::string line = text.substr(start, complete ? newline - start : std::string::npos);
    ++line_number;
    const std::size_t next = complete ? newline + 1 : text.size();
    const bool last = next >= text.size();
    try {
      if (!complete) throw InputError(file.string(), "", "no newline");
      const TrialRecord record =
          ParseTrialLine(line, file.string() + ":" + std::to_string(line_number));
      const std::string id = SweepIdOf(record);
      if (id.empty()) {
        throw InputError(file.string() + ":" + std::to_string(line_number), "sweep.id",
                         "missing: not a sweep's record");
      }
      const auto deaths = record.extra.at("sweep").find("worker_deaths");
      done[id] = {line, deaths != record.extra.at("sweep").end() && deaths->is_number_integer()
                            ? deaths->get<int>()
                            : 0};
      good_end = next;
    } catch (const InputError&) {
      if (!last) throw;
      // A killed sweep's last, torn line: drop it so that the trial is run again.
      if (torn_line != nullptr) *torn_line = line_number;
      std::filesystem::resize_file(file, good_end);
    }
    start = next;
  }
  return done;
}

ResultsAppender::ResultsAppender(const std::filesystem::path& file) : file_(file.string()) {
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(file_, "", std::string("cannot open for appending: ") + std::strerror(errno));
}

ResultsAppender::~ResultsAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void ResultsAppender::Append(const std::string& line) {
  const std::string whole = line + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t written = 0;
  while (written < whole.size()) {
    const ssize_t n = ::write(fd_, whole.data() + written, whole.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(file_, "", std::string("cannot append: ") + std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0)
    throw InputError(file_, "", std::string("cannot sync: ") + std::strerror(errno));
}

}  // namespace ihm::sweep
