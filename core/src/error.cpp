#include "mbobs/error.hpp"

#include "mbobs/text.hpp"

namespace mbobs {
// Out-of-line destructors give each type a key function, so its typeinfo lives once, in the
// core library, and exceptions thrown in a plugin are caught by type in the host.
// A message quotes what the user gave (a key, a name, a plugin's own error): its control bytes
// are written \xNN here, once, so no message breaks a line or reaches a terminal as an escape.
Error::Error(const std::string& message) : std::runtime_error(escapeControlBytes(message)) {}
Error::~Error() = default;
InputError::~InputError() = default;
NumericalError::~NumericalError() = default;
PluginError::~PluginError() = default;
}  // namespace mbobs
