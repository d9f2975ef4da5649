#pragma once
/// Error types of mbobs. Every error a user can cause (bad input, unknown plugin, numerical
/// failure) is reported as one of these, with a message that names the file, field or plugin.
/// A message is always one line: control bytes in it (a newline in a JSON key, an escape in a
/// name) are written as the four characters \xNN.
#include <stdexcept>
#include <string>

#define MBOBS_VISIBLE __attribute__((visibility("default")))

namespace mbobs {

/// Base of every mbobs error.
class MBOBS_VISIBLE Error : public std::runtime_error {
public:
  explicit Error(const std::string& message);
  ~Error() override;
};

/// The user gave something invalid (option, parameter, file). Exit code 2.
class MBOBS_VISIBLE InputError : public Error {
public:
  using Error::Error;
  ~InputError() override;
};

/// A computation could not be carried out (singular matrix, NaN state). Exit code 1.
class MBOBS_VISIBLE NumericalError : public Error {
public:
  using Error::Error;
  ~NumericalError() override;
};

/// A plugin could not be found, loaded, or threw. Carries the plugin's name in the message.
class MBOBS_VISIBLE PluginError : public Error {
public:
  using Error::Error;
  ~PluginError() override;
};

}  // namespace mbobs
