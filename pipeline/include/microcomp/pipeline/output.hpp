// Where results reach the disk, and the promises made there:
//
//  - microcomp replaces only what it made. A results folder carries a manifest
//    (manifest.json: the program, its version, the command and every file with
//    its size) and an existing folder is replaced only if it has one, is empty,
//    or the user said --force. A regular file is never deleted to make room for
//    a folder, --force or not.
//  - The output location is checked before any computation: a bad one is an
//    InputError (exit 2) naming the option and the reason, at once.
//  - Every byte is checked on its way out (write, close, fsync); a failure is a
//    WriteError (exit 3) naming the file, and nothing is committed.
//  - A results folder is built under a hidden sibling ".NAME.partial-PID" and
//    swapped into place by one rename (renameat2 RENAME_EXCHANGE): at every
//    instant either the old or the new complete result is visible. Where the
//    filesystem cannot exchange, two renames are used and a run killed between
//    them is undone by the next run, which puts the old result back.
//  - Concurrent runs into one folder take turns: the commit holds an exclusive
//    lock (flock) on the parent folder, so the last run to finish wins whole.
//  - A single-file output (a trace CSV) is written to a hidden sibling and
//    renamed over its final name.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace microcomp::pipeline {

/// The file that marks a folder as a microcomp result, written last at commit.
inline constexpr std::string_view kManifestFile = "manifest.json";

/// How an output may treat what is already at its path.
struct OutputOptions {
  /// The command-line option that named the path ("-o", "--trace"); errors name it.
  std::string option = "-o";
  /// The command writing the result ("extract", "mesh", ...), recorded in the manifest.
  std::string command;
  /// Replace an existing non-empty folder that is not a microcomp result (folders),
  /// or an existing file that is not one (single files). Never deletes a regular
  /// file to put a folder in its place.
  bool force = false;
};

/// The states ResultsDirectory::commit() passes through, in order, for fault
/// injection in tests.
enum class CommitStep {
  files_synced,  // every file and the folder are on disk; nothing new is visible yet
  locked,        // the parent folder's lock is held
  swapped,       // the new result is visible (exchange), or the old one moved aside (fallback)
  renamed,       // fallback only: the new result moved into place
  removing_old,  // the replaced result, hidden and unmarked, is being deleted
  done,
};

/// Test-only knobs of the commit: a callback as each step is reached (a test
/// kills the process there) and the two-rename fallback forced on.
struct CommitTesting {
  std::function<void(CommitStep)> at_step;
  bool without_exchange = false;
};

/// True if `folder` is a folder with a microcomp manifest.
bool is_microcomp_result(const std::filesystem::path& folder);

/// A results folder being written. Construct it before the computation: it checks
/// the location and creates the hidden work folder there, so a bad location fails
/// before any work. Write files at path(name), then commit().
class ResultsDirectory {
 public:
  /// Throws InputError (exit 2) naming options.option if final_path cannot hold the
  /// result: empty, too long, the current folder or one containing it, below a
  /// file, a symbolic link, an existing file, a non-empty folder that is not a
  /// microcomp result (unless options.force), or a parent that cannot be created
  /// or written.
  explicit ResultsDirectory(std::filesystem::path final_path, OutputOptions options = {},
                            CommitTesting testing = {});
  ResultsDirectory(const ResultsDirectory&) = delete;
  ResultsDirectory& operator=(const ResultsDirectory&) = delete;
  /// Removes the work folder unless commit() succeeded.
  ~ResultsDirectory();

  /// Where to write a file now (inside the hidden work folder).
  std::filesystem::path path(const std::string& file_name) const;
  /// Writes the manifest, syncs every file, and swaps the folder into place.
  /// Throws WriteError if a file cannot be synced or the swap fails, InputError if
  /// something that is not a microcomp result appeared at the path meanwhile.
  void commit();
  const std::filesystem::path& final_path() const { return final_; }

 private:
  /// Under the lock: puts the work folder at final_; returns where the replaced
  /// result now is (hidden), or an empty path if there was none.
  std::filesystem::path swap_into_place(const std::function<void(CommitStep)>& step);

  std::filesystem::path final_, temporary_;
  OutputOptions options_;
  CommitTesting testing_;
  bool committed_ = false;
};

/// A single result file being written: checked like a folder before the
/// computation, written to a hidden sibling, renamed over its name by commit().
/// An existing regular file is replaced only if its first line starts with
/// `header_start` (the first column microcomp writes there) or options.force;
/// a folder or anything else at the path is an InputError.
class ResultFile {
 public:
  ResultFile(std::filesystem::path final_path, std::string header_start, OutputOptions options);
  ResultFile(const ResultFile&) = delete;
  ResultFile& operator=(const ResultFile&) = delete;
  ~ResultFile();

  /// Where to write the content now.
  const std::filesystem::path& path() const { return temporary_; }
  /// Syncs the written file and renames it into place.
  void commit();
  const std::filesystem::path& final_path() const { return final_; }

 private:
  std::filesystem::path final_, temporary_;
  std::string header_start_;
  OutputOptions options_;
  bool committed_ = false;
};

/// Writes `content` to `path` (created or truncated) and checks every write and
/// the close. Throws WriteError naming the file with the system's reason.
void write_file(const std::filesystem::path& path, std::string_view content);
/// The same for content produced by `write` into a stream.
void write_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// SHA-256 of bytes as 64 lower-case hex digits (FIPS 180-4, by OpenSSL's libcrypto):
/// the fingerprint of the device file a result was computed from.
std::string sha256_hex(std::string_view bytes);

}  // namespace microcomp::pipeline
