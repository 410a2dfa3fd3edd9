// Link check: every relative link in the repository's Markdown files, and every
// Markdown file a source comment names, resolves to a file of the repository.
//   link_check ROOT [GENERATED...]
// Markdown links "[text](path#anchor)" resolve from the linking file's folder; a
// Markdown file named in a source comment resolves from the repository root, the
// source's folder or docs/, unless it is one the program writes (GENERATED, e.g.
// the validation report). Prints every broken one ("file:line: target"), exits 1.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

bool skipped_folder(const fs::path& p) {
  const std::string name = p.filename().string();
  return name == ".git" || name == "results" || name.rfind("build", 0) == 0 ||
         name.rfind(".", 0) == 0;
}

std::vector<fs::path> repository_files(const fs::path& root) {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory() && skipped_folder(it->path())) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) files.push_back(it->path());
  }
  return files;
}

bool is_source(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".cpp" || ext == ".hpp" || ext == ".cmake" || ext == ".py" || ext == ".sh" ||
         ext == ".in" || p.filename() == "CMakeLists.txt";
}

bool external(const std::string& target) {
  return target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0 ||
         target.empty() || target[0] == '#';
}

/// Broken relative links of one Markdown file.
int check_markdown(const fs::path& file, const fs::path& root) {
  static const std::regex link(R"(\]\(([^)\s#]*)(#[^)\s]*)?\))");
  std::ifstream in(file);
  int broken = 0, line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    for (auto m = std::sregex_iterator(line.begin(), line.end(), link); m != std::sregex_iterator();
         ++m) {
      const std::string target = (*m)[1];
      if (external(target)) continue;
      if (!fs::exists(file.parent_path() / target)) {
        std::cout << fs::relative(file, root).string() << ":" << line_no << ": " << target << "\n";
        ++broken;
      }
    }
  }
  return broken;
}

/// The comment part of a source line: after "//" (C++) or "#" (CMake, shell,
/// Python), or the whole line inside a C++ block comment.
std::string comment_of(const std::string& line, bool cpp, bool& in_block) {
  if (!cpp) {
    const auto hash = line.find('#');
    return hash == std::string::npos ? "" : line.substr(hash);
  }
  if (in_block) {
    const auto end = line.find("*/");
    if (end == std::string::npos) return line;
    in_block = false;
    return line.substr(0, end);
  }
  const auto slashes = line.find("//");
  const auto block = line.find("/*");
  if (block != std::string::npos && (slashes == std::string::npos || block < slashes)) {
    in_block = line.find("*/", block) == std::string::npos;
    return line.substr(block);
  }
  return slashes == std::string::npos ? "" : line.substr(slashes);
}

/// Markdown files named in one source file's comments that do not exist.
int check_source(const fs::path& file, const fs::path& root,
                 const std::vector<std::string>& generated) {
  static const std::regex name(R"(([A-Za-z0-9_./-]*[A-Za-z0-9_-]+\.md)\b)");
  const bool cpp = file.extension() == ".cpp" || file.extension() == ".hpp";
  std::ifstream in(file);
  int broken = 0, line_no = 0;
  bool in_block = false;
  for (std::string code; std::getline(in, code);) {
    ++line_no;
    const std::string line = comment_of(code, cpp, in_block);
    for (auto m = std::sregex_iterator(line.begin(), line.end(), name); m != std::sregex_iterator();
         ++m) {
      const std::string target = (*m)[1];
      if (external(target) || line.find("://") != std::string::npos) continue;
      const std::string file_name = fs::path(target).filename().string();
      if (std::find(generated.begin(), generated.end(), file_name) != generated.end()) continue;
      if (fs::exists(root / target) || fs::exists(file.parent_path() / target) ||
          fs::exists(root / "docs" / target))
        continue;
      std::cout << fs::relative(file, root).string() << ":" << line_no << ": " << target << "\n";
      ++broken;
    }
  }
  return broken;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: link_check ROOT [GENERATED...]\n";
    return 2;
  }
  const fs::path root = fs::canonical(argv[1]);
  const std::vector<std::string> generated(argv + 2, argv + argc);
  int broken = 0, markdown = 0, sources = 0;
  for (const fs::path& f : repository_files(root)) {
    if (f.extension() == ".md") {
      ++markdown;
      broken += check_markdown(f, root);
    } else if (is_source(f)) {
      ++sources;
      broken += check_source(f, root, generated);
    }
  }
  std::cout << markdown << " Markdown files, " << sources << " source files checked; " << broken
            << " broken reference(s)\n";
  return broken == 0 && markdown > 0 ? 0 : 1;
}
