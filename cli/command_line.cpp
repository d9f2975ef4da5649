// The command line as given, for the manifests of `mbobs run` and `mbobs merge`.
#include "commands.hpp"

namespace mbobs::cli {
namespace {
std::vector<std::string>& stored() {
  static std::vector<std::string> line;
  return line;
}
}  // namespace

void setCommandLine(int argc, char** argv) { stored().assign(argv, argv + argc); }
const std::vector<std::string>& commandLine() { return stored(); }

}  // namespace mbobs::cli
