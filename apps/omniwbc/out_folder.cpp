#include "out_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "omniwbc/io/run_files.hpp"

namespace omniwbc::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// A name a marker may list: one entry of the folder itself, never the lock, "." or "..".
bool plainName(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos && n != kFolderLock &&
         n != kRunMarker;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 5; ++i) s += (i ? ", " : "") + names[i];
  return names.size() > 5 ? s + fmt::format(" and {} more", names.size() - 5) : s;
}

}  // namespace

FolderLock::FolderLock(const fs::path& dir, const std::string& option) {
  const std::string path = (dir / kFolderLock).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw UsageError(fmt::format("{} {}: cannot write in the folder ({})", option, dir.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string pid(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    pid.erase(std::remove(pid.begin(), pid.end(), '\n'), pid.end());
    ::close(fd_);
    fd_ = -1;
    throw UsageError(fmt::format("{} {}: the folder is in use by another omniwbc run ({}lock {}): wait for it to "
                                 "end, or choose another folder",
                                 option, dir.string(), pid.empty() ? "" : "pid " + pid + ", ", kFolderLock));
  }
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, me.data(), me.size(), 0);
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

void makeOutFolder(const fs::path& dir, const std::string& option) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw UsageError(fmt::format("{} {}: is a file, not a folder", option, dir.string()));
  fs::create_directories(dir, ec);
  if (ec) throw UsageError(fmt::format("{} {}: cannot create the folder: {}", option, dir.string(), ec.message()));
}

void writeOutFile(const std::string& path, const std::string& text) {
  const fs::path p(path);
  std::error_code ec;
  const fs::file_status st = fs::status(p, ec);
  if (fs::is_directory(st)) throw UsageError(fmt::format("--out {}: is a folder, not a file", path));
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw UsageError(fmt::format("--out {}: is not a regular file (a device or a pipe): name a file", path));
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec))
    throw UsageError(fmt::format("--out {}: the folder {} does not exist", path, parent.string()));
  const std::string tmp = path + ".tmp";  // writeFileAtomically's: can it be made here?
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw UsageError(fmt::format("--out {}: cannot write in the folder {} ({})", path, parent.string(), std::strerror(errno)));
  ::close(fd);
  report::writeFileAtomically(path, text);
}

OutFolder::OutFolder(const std::string& path, OutOptions options) : path_(path), opt_(std::move(options)) {
  std::error_code ec;
  for (fs::path p = path_; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  makeOutFolder(path_);
  try {
    lock_ = std::make_unique<FolderLock>(path_);
    check();
    files_ = opt_.claims;
    if (opt_.staged) {
      files_.push_back(kStaging);
      fs::remove_all(path_ / kStaging, ec);  // a crashed run's, if its marker was lost
    }
    started_ = utcNow();
    writeMarker("running", -1);
    if (opt_.staged) {
      fs::create_directory(path_ / kStaging, ec);
      if (ec) throw report::WriteError((path_ / kStaging).string(), "cannot create the folder: " + ec.message());
    }
  } catch (...) {
    abandon();
    throw;
  }
}

OutFolder::~OutFolder() {
  if (!done_) abandon();
}

fs::path OutFolder::dir() const { return opt_.staged ? path_ / kStaging : path_; }

void OutFolder::check() {
  const std::string where = "--out " + path_.string();
  const std::string pass = opt_.resume_option.empty() ? "pass --force to replace"
                                                      : "pass " + opt_.resume_option + " to continue it or --force to replace";
  std::vector<std::string> earlier;  // what --force removes
  std::error_code ec;
  if (fs::exists(path_ / kRunMarker, ec)) {
    json m;
    {
      std::ifstream in(path_ / kRunMarker);
      m = json::parse(in, nullptr, false);
    }
    if (!m.is_object()) m = json::object();
    const std::string command = m.value("command", std::string("?")), state = m.value("state", std::string("?"));
    if (opt_.keep) {
      if (command != opt_.command)
        throw UsageError(fmt::format("{} holds an omniwbc {} run, not a {} to continue: choose another folder, or "
                                     "--force to replace it",
                                     where, command, opt_.command));
      return;
    }
    if (!opt_.force) {
      const std::string when = m.value("started", std::string());
      const std::string what = state == "running" ? "unfinished: it stopped before it completed" : state;
      throw UsageError(fmt::format("{} holds an earlier omniwbc {} run ({}{}): {} it (its files are removed "
                                   "first), or choose another folder",
                                   where, command, what, when.empty() ? "" : ", started " + when, pass));
    }
    if (m.contains("files") && m["files"].is_array())
      for (const json& f : m["files"])
        if (f.is_string() && plainName(f.get<std::string>())) earlier.push_back(f.get<std::string>());
  } else if (!opt_.keep) {
    std::vector<std::string> present;  // no marker: an older omniwbc's output, or the user's files
    for (const std::string& c : opt_.claims)
      if (fs::exists(fs::symlink_status(path_ / c, ec))) present.push_back(c);
    if (present.empty()) return;  // the run's files go beside whatever the folder holds
    if (!opt_.force)
      throw UsageError(fmt::format("{} holds {} without a {} marker (an older omniwbc's output, or files of yours): "
                                   "{} them, or choose another folder",
                                   where, joined(present), kRunMarker, pass));
  } else {
    return;  // --resume of a folder without a marker: the command checks what it holds
  }
  if (!opt_.force) return;
  // --force: the earlier run's files and what this run writes; nothing else.
  earlier.insert(earlier.end(), opt_.claims.begin(), opt_.claims.end());
  earlier.push_back(kStaging);
  for (const std::string& name : earlier) {
    for (const fs::path& p : {path_ / name, path_ / (name + ".tmp")}) {
      fs::remove_all(p, ec);
      if (ec) throw UsageError(fmt::format("--force: cannot remove {}: {}", p.string(), ec.message()));
    }
  }
  fs::remove(path_ / kRunMarker, ec);
}

void OutFolder::writeMarker(const std::string& state, int exit_status) const {
  json m;
  m["tool"] = "omniwbc";
  m["command"] = opt_.command;
  m["state"] = state;
  m["pid"] = ::getpid();
  m["started"] = started_;
  if (state != "running") m["finished"] = utcNow();
  if (exit_status >= 0) m["exit_status"] = exit_status;
  m["files"] = files_;
  report::writeFileAtomically((path_ / kRunMarker).string(), m.dump(2) + "\n");
}

void OutFolder::complete(int exit_status, const std::string& state) {
  if (opt_.staged) {
    const fs::path staging = path_ / kStaging;
    std::error_code ec;
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(staging, ec)) names.push_back(e.path().filename().string());
    if (ec) throw report::WriteError(staging.string(), "cannot list the run's files: " + ec.message());
    bool listed = true;
    for (const std::string& n : names)
      if (std::find(files_.begin(), files_.end(), n) == files_.end()) {
        files_.push_back(n);
        listed = false;
      }
    if (!listed) writeMarker("running", -1);
    for (const std::string& n : names) {
      fs::rename(staging / n, path_ / n, ec);
      if (ec) throw report::WriteError((path_ / n).string(), "cannot move it into place: " + ec.message());
      moved_.push_back(n);
    }
    fs::remove(staging, ec);
    files_ = moved_;  // the marker lists what the run left
  }
  writeMarker(state, exit_status);
  done_ = true;
}

std::string OutFolder::unstaged(std::string text) const {
  if (!opt_.staged) return text;
  const std::string from = (path_ / kStaging).string(), to = path_.string();
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

void OutFolder::abandon() noexcept {
  done_ = true;
  std::error_code ec;
  auto removeMadeFolders = [&] {  // the folders this run made, if nothing else is in them
    if (created_.empty()) return;
    if (lock_) fs::remove(path_ / kFolderLock, ec);  // never another run's lock (two runs racing into a new folder)
    lock_.reset();
    for (const fs::path& d : created_) fs::remove(d, ec);
  };
  if (started_.empty()) {  // refused before it began: the folder is as it was
    removeMadeFolders();
    return;
  }
  if (!opt_.staged) {  // in place (a sweep's rows are kept for --resume): marked failed
    const bool wrote = std::any_of(opt_.claims.begin(), opt_.claims.end(),
                                   [&](const std::string& c) { return fs::exists(path_ / c, ec); });
    if (!wrote) {  // refused before it wrote anything (say, --resume of a folder without a sweep)
      fs::remove(path_ / kRunMarker, ec);
      removeMadeFolders();
      return;
    }
    try {
      writeMarker("failed", -1);
    } catch (...) {
    }
    return;
  }
  fs::remove_all(path_ / kStaging, ec);
  for (const std::string& n : moved_) fs::remove_all(path_ / n, ec);
  fs::remove(path_ / kRunMarker, ec);
  removeMadeFolders();
}

}  // namespace omniwbc::cli
