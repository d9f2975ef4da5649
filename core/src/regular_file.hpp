#pragma once
/// Opening an input file that a user named: only a regular file is read, and opening never
/// blocks (a FIFO would wait for a writer; /dev/zero or /dev/urandom would never end).
#include <string>

namespace mbobs::detail {

/// A read-only descriptor of the regular file `path` (close it with ::close). Throws InputError
/// "<path>: cannot read: <reason>" if it cannot be opened, "…: it is a folder, not a file" for a
/// folder and "…: it is not a regular file (a FIFO|a character device|…)" for anything else.
/// `cannotOpen`, if not empty, replaces the whole message after "<path>: " when open() fails.
int openRegularFile(const std::string& path, const std::string& cannotOpen = "");

}  // namespace mbobs::detail
