#include "json_file.hpp"

#include "mbobs/error.hpp"
#include "mbobs/json_text.hpp"

namespace mbobs::cli {

nlohmann::json readJsonFile(const std::string& path, const std::string& option) {
  try {
    return readStrictJsonFile(path);
  } catch (const InputError& e) {
    throw InputError(option + ": " + e.what());
  }
}

}  // namespace mbobs::cli
