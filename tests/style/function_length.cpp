// Lists the functions of the library sources whose bodies are longer than a
// bar (lines from the opening to the closing brace) and fails if there is any.
//
// A small lexer, not a parser: it skips comments, string and character
// literals, and classifies each top-level brace by the text before it: a
// namespace, class, struct, union or enum opens a scope that may hold
// functions; a brace after a closing parenthesis (with optional qualifiers)
// opens a function body, whose nested braces belong to it.
//
// Usage: function_length <max lines> <file>...
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct LongFunction {
  std::string file, name;
  int first_line = 0, lines = 0;
};

// The source with comments and literals blanked (newlines kept, so line
// numbers stay), which leaves only the braces that delimit code.
std::string code_only(const std::string& s) {
  std::string out(s.size(), ' ');
  std::size_t i = 0;
  while (i < s.size()) {
    if (s.compare(i, 2, "//") == 0) {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (s.compare(i, 2, "/*") == 0) {
      const std::size_t end = s.find("*/", i + 2);
      const std::size_t stop = end == std::string::npos ? s.size() : end + 2;
      for (; i < stop; ++i)
        if (s[i] == '\n') out[i] = '\n';
    } else if (s.compare(i, 2, "R\"") == 0) {
      const std::size_t open = s.find('(', i);
      const std::string close = ")" + s.substr(i + 2, open - i - 2) + "\"";
      const std::size_t end = s.find(close, open);
      const std::size_t stop = end == std::string::npos ? s.size() : end + close.size();
      for (; i < stop; ++i)
        if (s[i] == '\n') out[i] = '\n';
    } else if (s[i] == '"' || (s[i] == '\'' && (i == 0 || !std::isxdigit(s[i - 1])))) {
      const char quote = s[i++];
      while (i < s.size() && s[i] != quote) i += s[i] == '\\' ? 2 : 1;
      ++i;
    } else {
      out[i] = s[i];
      ++i;
    }
  }
  return out;
}

bool opens_scope(const std::string& head) {
  std::istringstream words(head);
  for (std::string w; words >> w;) {
    if (w.find('(') != std::string::npos) return false;
    for (const char* k : {"namespace", "struct", "class", "union", "enum"})
      if (w == k) return true;
  }
  return false;
}

std::string function_name(const std::string& head) {
  const std::size_t paren = head.find('(');
  std::size_t end = paren == std::string::npos ? head.size() : paren;
  while (end > 0 && std::isspace(static_cast<unsigned char>(head[end - 1]))) --end;
  std::size_t begin = end;
  while (begin > 0 && !std::isspace(static_cast<unsigned char>(head[begin - 1]))) --begin;
  return head.substr(begin, end - begin);
}

void scan(const std::string& file, int max_lines, std::vector<LongFunction>& found) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string code = code_only(buffer.str());
  enum class Brace { scope, function, other };
  std::vector<Brace> stack;
  std::string head;  // the text since the last ';', '{' or '}' at scope level
  int line = 1, function_depth = 0, body_start = 0;
  std::string body_name;
  for (char c : code) {
    if (c == '\n') ++line;
    if (function_depth > 0) {
      if (c == '{') ++function_depth;
      if (c == '}' && --function_depth == 0) {
        const int lines = line - body_start + 1;
        if (lines > max_lines) found.push_back({file, body_name, body_start, lines});
        head.clear();
      }
      continue;
    }
    if (c == '{') {
      if (opens_scope(head)) {
        stack.push_back(Brace::scope);
      } else if (head.find(')') != std::string::npos) {
        function_depth = 1;
        body_start = line;
        body_name = function_name(head);
      } else {
        stack.push_back(Brace::other);
      }
      head.clear();
    } else if (c == '}') {
      if (!stack.empty()) stack.pop_back();
      head.clear();
    } else if (c == ';') {
      head.clear();
    } else if (stack.empty() || stack.back() == Brace::scope) {
      head += c == '\n' ? ' ' : c;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: function_length <max lines> <file>...\n";
    return 2;
  }
  const int max_lines = std::atoi(argv[1]);
  std::vector<LongFunction> found;
  for (int i = 2; i < argc; ++i) scan(argv[i], max_lines, found);
  for (const LongFunction& f : found)
    std::cout << f.file << ":" << f.first_line << ": " << f.name << " has " << f.lines
              << " lines (bar " << max_lines << ")\n";
  std::cout << found.size() << " function(s) over " << max_lines << " lines in " << argc - 2
            << " files\n";
  return found.empty() ? 0 : 1;
}
