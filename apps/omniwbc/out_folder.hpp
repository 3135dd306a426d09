#pragma once
// An --out folder held by one run of the tool (docs/cli.md "Output folders").
// The folder is checked (a folder, writable), locked for the run
// (.omniwbc-lock, flock: a second run into it is refused), refused if it holds
// an earlier run unless --force (which removes that run's files first, never
// files the tool did not write), and marked: .omniwbc-run names the command,
// its state (running, complete, interrupted, failed) and the files it wrote.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace omniwbc::cli {

inline constexpr const char* kRunMarker = ".omniwbc-run";
inline constexpr const char* kFolderLock = ".omniwbc-lock";
inline constexpr const char* kStaging = ".omniwbc-partial";

/// An exclusive lock on DIR/.omniwbc-lock for the holder's lifetime (the file
/// holds the holder's pid, for the message of the run it refuses).
class FolderLock {
 public:
  /// UsageError if the folder cannot be written or another run holds it
  /// (the message names the folder after `option`).
  explicit FolderLock(const std::filesystem::path& dir, const std::string& option = "--out");
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// The folder a command writes into, made if missing: UsageError (exit 2) if it
/// is a file or cannot be made.
void makeOutFolder(const std::filesystem::path& dir, const std::string& option = "--out");

/// Writes one --out file completely or not at all (a temporary name, renamed).
/// UsageError (exit 2) if the path is a folder or a device, or its folder is
/// missing or cannot be written; report::WriteError (exit 3) if writing fails.
void writeOutFile(const std::string& path, const std::string& text);

struct OutOptions {
  std::string command;              ///< "sim", "sweep": written in the marker
  std::vector<std::string> claims;  ///< the top-level names the run writes
  bool force = false;               ///< remove an earlier run's files first
  bool keep = false;                ///< continue the run the folder holds (sweep --resume): same command
  bool staged = false;              ///< write into dir() = a staging folder, moved into place by complete()
  std::string resume_option;        ///< named in the refusal when the command can continue a run ("--resume")
};

class OutFolder {
 public:
  /// Makes, locks, checks, clears (--force) and marks the folder; UsageError
  /// naming the folder and what to do when it cannot be used.
  OutFolder(const std::string& path, OutOptions options);
  /// A run that did not complete: staged, its files are removed (and the
  /// folder if the run made it); in place, the marker says "failed".
  ~OutFolder();
  OutFolder(const OutFolder&) = delete;
  OutFolder& operator=(const OutFolder&) = delete;

  /// Where the run writes: the staging folder when staged, else the folder.
  std::filesystem::path dir() const;
  /// Everything is written: staged files are moved into place and the marker
  /// says `state` with the exit status. Throws report::WriteError.
  void complete(int exit_status, const std::string& state = "complete");
  /// `text` with the staging folder's path replaced by the folder's (for messages).
  std::string unstaged(std::string text) const;

 private:
  void check();
  void writeMarker(const std::string& state, int exit_status) const;
  void abandon() noexcept;

  std::filesystem::path path_;
  OutOptions opt_;
  std::vector<std::filesystem::path> created_;  // the folders this run made, deepest first
  std::vector<std::string> files_;              // what the marker lists
  std::vector<std::string> moved_;              // staged entries already moved into place
  std::string started_;
  std::unique_ptr<FolderLock> lock_;
  bool done_ = false;
};

}  // namespace omniwbc::cli
