#include "mbobs/error.hpp"

namespace mbobs {
// Out-of-line destructors give each type a key function, so its typeinfo lives once, in the
// core library, and exceptions thrown in a plugin are caught by type in the host.
Error::Error(const std::string& message) : std::runtime_error(message) {}
Error::~Error() = default;
InputError::~InputError() = default;
NumericalError::~NumericalError() = default;
PluginError::~PluginError() = default;
}  // namespace mbobs
