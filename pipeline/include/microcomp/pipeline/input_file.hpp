// Reading an input file whole: a device, study, design, fit result or CSV file.
#pragma once

#include <filesystem>
#include <string>

namespace microcomp::pipeline {

/// The file's text, as bytes. Throws InputError("", why, path) if it is a
/// folder ("is a folder, not a <what>"), does not exist or cannot be read
/// ("cannot open the <what> (no such file | not readable)").
std::string read_input_file(const std::filesystem::path& path, const std::string& what);

}  // namespace microcomp::pipeline
