#include "microcomp/pipeline/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <limits.h>
#include <openssl/evp.h>
#include <signal.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/version.hpp"

namespace microcomp::pipeline {
namespace fs = std::filesystem;

namespace {

// The hidden work names add ".NAME.partial-PID" (up to 17 bytes to NAME) and the
// files inside add up to this many bytes to the folder's path.
constexpr std::size_t kHiddenNameExtra = 24;
constexpr std::size_t kLongestInnerName = 96;

std::string reason(int error_number) {
  return std::error_code(error_number, std::generic_category()).message();
}

InputError location_error(const OutputOptions& options, const std::string& message) {
  return InputError(options.option, message, "command line");
}

/// The path made absolute and normal, without a trailing separator.
fs::path normal_absolute(const fs::path& p) {
  fs::path a = fs::absolute(p).lexically_normal();
  if (a.filename().empty() && a.has_parent_path() && a != a.root_path()) a = a.parent_path();
  return a;
}

/// The path as the user gave it, normalised ("./out/" -> "out"): the name shown
/// in messages and the one the work sibling is named after.
fs::path normal_relative(const fs::path& p) {
  fs::path n = p.lexically_normal();
  if (n.filename().empty() && n.has_parent_path() && n != n.root_path()) n = n.parent_path();
  return n;
}

bool is_prefix_of(const fs::path& prefix, const fs::path& p) {
  auto a = prefix.begin(), b = p.begin();
  for (; a != prefix.end(); ++a, ++b)
    if (b == p.end() || *a != *b) return false;
  return true;
}

/// Checks what a path's name and ancestors allow, before anything is created:
/// not empty, not too long, not the current folder or one containing it, not
/// below a file.
void check_path_shape(const fs::path& requested, const OutputOptions& options) {
  if (requested.empty()) throw location_error(options, "the output path is empty");
  const fs::path target = normal_absolute(requested);
  if (target == target.root_path() || target.filename() == "..")
    throw location_error(options, fmt::format("'{}' is not a place for results: name a folder "
                                              "or file below it",
                                              requested.string()));
  std::error_code ec, resolve_ec;
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path resolved = fs::weakly_canonical(target, resolve_ec);
  if (!cwd.empty() && is_prefix_of(resolve_ec ? target : resolved, cwd))
    throw location_error(options, fmt::format("'{}' is the current folder or contains it; "
                                              "results go into a folder of their own",
                                              requested.string()));
  for (const auto& part : target)
    if (part.string().size() + kHiddenNameExtra > NAME_MAX)
      throw location_error(options,
                           fmt::format("the name '{}...' is too long ({} bytes; at most {})",
                                       part.string().substr(0, 32), part.string().size(),
                                       NAME_MAX - kHiddenNameExtra));
  if (target.string().size() + kHiddenNameExtra + kLongestInnerName >= PATH_MAX)
    throw location_error(
        options, fmt::format("the path is too long ({} bytes; at most {})", target.string().size(),
                             PATH_MAX - kHiddenNameExtra - kLongestInnerName));
  for (fs::path p = target.parent_path(); !p.empty(); p = p.parent_path()) {
    const fs::file_status s = fs::status(p, ec);
    if (s.type() == fs::file_type::not_found) {
      if (p == p.root_path()) break;
      continue;
    }
    if (s.type() != fs::file_type::directory)
      throw location_error(options, fmt::format("'{}' is a file, not a folder, so nothing can "
                                                "be written below it",
                                                p.string()));
    break;
  }
}

bool folder_is_empty(const fs::path& p) {
  std::error_code ec;
  return fs::directory_iterator(p, ec) == fs::directory_iterator();
}

/// What is at a results folder's path may be replaced: nothing, an empty folder,
/// a microcomp result, or (with --force) any folder. Never a file or a link.
void check_folder_replaceable(const fs::path& final_path, const OutputOptions& options) {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(final_path, ec);
  switch (s.type()) {
    case fs::file_type::not_found:
      return;
    case fs::file_type::directory:
      if (folder_is_empty(final_path) || is_microcomp_result(final_path) || options.force) return;
      throw location_error(options,
                           fmt::format("'{}' holds files microcomp did not write (it has no {}); "
                                       "choose another folder, or pass --force to replace it",
                                       final_path.string(), kManifestFile));
    case fs::file_type::symlink:
      throw location_error(options, fmt::format("'{}' is a symbolic link; name the folder itself",
                                                final_path.string()));
    default:
      throw location_error(options,
                           fmt::format("'{}' is a file; microcomp writes a folder there and does "
                                       "not replace a file (choose another path)",
                                       final_path.string()));
  }
}

/// A file output replaces a regular file that microcomp wrote (its first line
/// starts with the header microcomp writes there) or, with --force, any regular file.
void check_file_replaceable(const fs::path& final_path, const std::string& header_start,
                            const OutputOptions& options) {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(final_path, ec);
  if (s.type() == fs::file_type::not_found) return;
  if (s.type() == fs::file_type::directory)
    throw location_error(options, fmt::format("'{}' is a folder; name a file to write (e.g. "
                                              "'{}/trace.csv')",
                                              final_path.string(), final_path.string()));
  if (s.type() != fs::file_type::regular)
    throw location_error(options, fmt::format("'{}' is not a regular file", final_path.string()));
  std::ifstream in(final_path);
  std::string first_line;
  std::getline(in, first_line);
  if (first_line.starts_with(header_start) || options.force) return;
  throw location_error(options, fmt::format("'{}' exists and is not a microcomp table (its first "
                                            "line does not start with '{}'); choose another "
                                            "name, or pass --force to replace it",
                                            final_path.string(), header_start));
}

fs::path parent_of(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

fs::path hidden_sibling(const fs::path& final_path, const char* tag) {
  return parent_of(final_path) /
         fmt::format(".{}.{}-{}", final_path.filename().string(), tag, ::getpid());
}

void create_parent(const fs::path& final_path, const OutputOptions& options) {
  std::error_code ec;
  fs::create_directories(parent_of(final_path), ec);
  if (ec)
    throw location_error(options, fmt::format("cannot create the folder '{}': {}",
                                              parent_of(final_path).string(), ec.message()));
}

/// An exclusive flock on a folder, held while this object lives: commits into
/// one parent folder take turns. The folder itself is the lock, so none is left behind.
class FolderLock {
 public:
  FolderLock(const fs::path& folder, const OutputOptions& options)
      : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0)
      throw location_error(options,
                           fmt::format("cannot open '{}': {}", folder.string(), reason(errno)));
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd_);
      throw location_error(options,
                           fmt::format("cannot lock '{}': {}", folder.string(), reason(e)));
    }
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock() { ::close(fd_); }  // closing releases the lock
  int fd() const { return fd_; }

 private:
  int fd_;
};

bool process_is_gone(const std::string& pid_text) {
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (pid_text.empty() || !std::all_of(pid_text.begin(), pid_text.end(), digit)) return false;
  const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

/// Clears what killed runs left beside final_path: a ".NAME.partial-PID" is
/// removed; a ".NAME.old-PID" (a result moved aside by the two-rename commit) is
/// put back if nothing took its place, else removed. A live run's files stay.
void clear_dead_leftovers(const fs::path& final_path) {
  const std::string name = final_path.filename().string();
  std::error_code ec;
  std::vector<fs::path> partial, old;
  for (const auto& entry : fs::directory_iterator(parent_of(final_path), ec)) {
    const std::string f = entry.path().filename().string();
    for (auto [tag, list] : {std::pair{".partial-", &partial}, std::pair{".old-", &old}}) {
      const std::string prefix = "." + name + tag;
      if (f.starts_with(prefix) && process_is_gone(f.substr(prefix.size())))
        list->push_back(entry.path());
    }
  }
  for (const fs::path& p : old) {
    if (fs::symlink_status(final_path, ec).type() == fs::file_type::not_found)
      fs::rename(p, final_path, ec);
    else
      fs::remove_all(p, ec);
  }
  for (const fs::path& p : partial) fs::remove_all(p, ec);
}

/// fsync on a file or folder; the data is on disk before it is given its name.
void sync_path(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw WriteError(p.string(), reason(errno));
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0 && e != EINVAL) throw WriteError(p.string(), reason(e));  // EINVAL: cannot sync
}

void sync_tree(const fs::path& folder) {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.is_regular_file() || entry.is_directory()) paths.push_back(entry.path());
  for (const fs::path& p : paths) sync_path(p);
  sync_path(folder);
}

void write_manifest(const fs::path& folder, const OutputOptions& options) {
  std::vector<std::pair<std::string, std::uintmax_t>> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.is_regular_file())
      files.emplace_back(fs::relative(entry.path(), folder).generic_string(), entry.file_size());
  std::sort(files.begin(), files.end());
  nlohmann::ordered_json doc;
  doc["program"] = "microcomp";
  doc["version"] = kVersion;
  doc["command"] = options.command;
  doc["files"] = nlohmann::ordered_json::array();
  for (const auto& [name, bytes] : files)
    doc["files"].push_back({{"name", name}, {"bytes", bytes}});
  write_file(folder / std::string(kManifestFile), doc.dump(2) + "\n");
}

/// renameat2 with flags; false (errno set) where it fails.
bool rename_with(const fs::path& from, const fs::path& to, unsigned flags) {
  return ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags) == 0;
}

bool unsupported(int e) { return e == EINVAL || e == ENOSYS || e == EOPNOTSUPP; }

void rename_or_throw(const fs::path& from, const fs::path& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) throw WriteError(to.string(), reason(errno));
}

}  // namespace

bool is_microcomp_result(const fs::path& folder) {
  std::error_code ec;
  const fs::path manifest = folder / std::string(kManifestFile);
  if (!fs::is_regular_file(fs::symlink_status(manifest, ec))) return false;
  std::ifstream in(manifest);
  const auto doc = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return doc.is_object() && doc.value("program", "") == "microcomp";
}

ResultsDirectory::ResultsDirectory(fs::path final_path, OutputOptions options,
                                   CommitTesting testing)
    : options_(std::move(options)), testing_(std::move(testing)) {
  check_path_shape(final_path, options_);
  final_ = normal_relative(final_path);
  check_folder_replaceable(final_, options_);
  create_parent(final_, options_);
  {
    const FolderLock lock(parent_of(final_), options_);
    clear_dead_leftovers(final_);
  }
  temporary_ = hidden_sibling(final_, "partial");
  std::error_code ec;
  fs::remove_all(temporary_, ec);
  if (!fs::create_directory(temporary_, ec) || ec)
    throw location_error(options_,
                         fmt::format("cannot write into '{}': {}", parent_of(final_).string(),
                                     ec ? ec.message() : std::string("exists")));
}

ResultsDirectory::~ResultsDirectory() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(temporary_, ignored);
  }
}

fs::path ResultsDirectory::path(const std::string& file_name) const {
  return temporary_ / file_name;
}

void ResultsDirectory::commit() {
  const auto step = [this](CommitStep s) {
    if (testing_.at_step) testing_.at_step(s);
  };
  write_manifest(temporary_, options_);
  sync_tree(temporary_);
  step(CommitStep::files_synced);
  fs::path old_result;  // where the replaced result sits, hidden, after the swap
  {
    const FolderLock lock(parent_of(final_), options_);
    step(CommitStep::locked);
    check_folder_replaceable(final_, options_);  // again: another process may have written there
    old_result = swap_into_place(step);
    committed_ = true;
    // The rename is made durable where the folder can be synced.
    if (const int fd = ::open(parent_of(final_).c_str(), O_RDONLY | O_CLOEXEC); fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
  if (!old_result.empty()) {
    std::error_code ec;
    fs::remove(old_result / std::string(kManifestFile), ec);  // it stops looking like a result
    step(CommitStep::removing_old);
    fs::remove_all(old_result, ec);
  }
  step(CommitStep::done);
}

fs::path ResultsDirectory::swap_into_place(const std::function<void(CommitStep)>& step) {
  std::error_code ec;
  if (fs::symlink_status(final_, ec).type() == fs::file_type::not_found) {
    if (rename_with(temporary_, final_, RENAME_NOREPLACE)) {
      step(CommitStep::swapped);
      return {};
    }
    if (unsupported(errno)) {  // no renameat2 flags here; the lock keeps other runs out
      rename_or_throw(temporary_, final_);
      step(CommitStep::swapped);
      return {};
    }
    if (errno != EEXIST) throw WriteError(final_.string(), reason(errno));
    check_folder_replaceable(final_, options_);  // something outside microcomp put it there
  }
  if (!testing_.without_exchange) {
    if (rename_with(temporary_, final_, RENAME_EXCHANGE)) {
      step(CommitStep::swapped);
      return temporary_;  // the old result now has the work folder's hidden name
    }
    if (!unsupported(errno)) throw WriteError(final_.string(), reason(errno));
  }
  // No exchange on this filesystem: the old result goes aside, then the new one
  // in. A run killed between the two is undone by the next (clear_dead_leftovers).
  const fs::path old_result = hidden_sibling(final_, "old");
  rename_or_throw(final_, old_result);
  step(CommitStep::swapped);
  rename_or_throw(temporary_, final_);
  step(CommitStep::renamed);
  return old_result;
}

ResultFile::ResultFile(fs::path final_path, std::string header_start, OutputOptions options)
    : final_(normal_relative(final_path)),
      header_start_(std::move(header_start)),
      options_(std::move(options)) {
  check_path_shape(final_, options_);
  check_file_replaceable(final_, header_start_, options_);
  create_parent(final_, options_);
  clear_dead_leftovers(final_);
  temporary_ = hidden_sibling(final_, "partial");
  const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    throw location_error(options_, fmt::format("cannot write into '{}': {}",
                                               parent_of(final_).string(), reason(errno)));
  ::close(fd);
}

ResultFile::~ResultFile() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

void ResultFile::commit() {
  sync_path(temporary_);
  check_file_replaceable(final_, header_start_, options_);
  rename_or_throw(temporary_, final_);
  committed_ = true;
  sync_path(parent_of(final_));
}

void write_file(const fs::path& path, std::string_view content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw WriteError(path.string(), reason(errno));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = n < 0 ? errno : EIO;
      ::close(fd);
      throw WriteError(path.string(), reason(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw WriteError(path.string(), reason(errno));
}

void write_file(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  std::ostringstream buffer;
  write(buffer);
  if (!buffer) throw WriteError(path.string(), "the content could not be formatted");
  write_file(path, buffer.view());
}

std::string sha256_hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 (OpenSSL EVP_Digest) failed");
  std::string hex;
  for (unsigned int k = 0; k < length; ++k) hex += fmt::format("{:02x}", digest[k]);
  return hex;
}

}  // namespace microcomp::pipeline
