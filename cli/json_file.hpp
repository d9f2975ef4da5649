#pragma once
/// Reading a JSON file given on the command line, with errors that name the file.
#include <string>

#include <nlohmann/json.hpp>

namespace mbobs::cli {

/// Reads the file strictly (mbobs/json_text.hpp); throws InputError "OPTION: PATH: ..." (with
/// line and column for a syntax error).
nlohmann::json readJsonFile(const std::string& path, const std::string& option);

}  // namespace mbobs::cli
