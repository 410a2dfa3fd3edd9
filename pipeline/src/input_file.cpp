#include "microcomp/pipeline/input_file.hpp"

#include <fstream>
#include <sstream>

#include "microcomp/core/errors.hpp"

namespace microcomp::pipeline {

std::string read_input_file(const std::filesystem::path& path, const std::string& what) {
  if (std::filesystem::is_directory(path))
    throw InputError("", "is a folder, not a " + what, path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError("",
                     "cannot open the " + what + " (" +
                         (std::filesystem::exists(path) ? "not readable" : "no such file") + ")",
                     path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace microcomp::pipeline
