#include "mbobs/json_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>
#include <vector>

#include <unistd.h>

#include "regular_file.hpp"

namespace mbobs {
namespace {

using nlohmann::json;

/// "line L, column C" of the byte at `offset` (both 1-based, columns counted in bytes as the
/// JSON library counts them).
std::string lineAndColumn(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// Where the structure of `text` (assumed a valid JSON prefix up to there) first nests deeper
/// than kMaxJsonDepth, or first holds a number that does not fit a double; npos if nowhere.
/// Run only after the parser has found one of the two, to say where: the library's callback
/// and its range error carry no position.
std::size_t locateTrouble(std::string_view text, bool depth) {
  std::size_t level = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {  // skip a string, with its escapes
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
    } else if (c == '[' || c == '{') {
      if (depth && ++level > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      if (level > 0) --level;
    } else if (!depth && (c == '-' || (c >= '0' && c <= '9'))) {
      std::size_t end = i;
      while (end < text.size() && std::strchr("+-.0123456789eE", text[end]) != nullptr) ++end;
      const std::string token(text.substr(i, end - i));
      if (!std::isfinite(std::strtod(token.c_str(), nullptr))) return i;
      i = end - 1;
    }
  }
  return std::string_view::npos;
}

[[noreturn]] void notJson(const std::string& file, const std::string& what) {
  throw InputError(file + ": not valid JSON: " + what);
}

/// The library's message without its "[json.exception.parse_error.101] " prefix, and with the
/// non-ASCII bytes of the token it quotes as \xNN (that token may be invalid UTF-8).
std::string withoutPrefix(const std::string& what) {
  const auto start = what.find("] ");
  std::string out;
  for (const char c : start == std::string::npos ? what : what.substr(start + 2)) {
    if (static_cast<unsigned char>(c) < 0x80) {
      out += c;
    } else {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[static_cast<unsigned char>(c) >> 4];
      out += hex[static_cast<unsigned char>(c) & 15];
    }
  }
  return out;
}

}  // namespace

std::string jsonPointerToken(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

json parseStrictJson(std::string_view text, const std::string& file) {
  // Track the path while parsing, to reject a key given twice in one object (nlohmann would
  // silently keep the last), and the depth.
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::set<std::string> keys;
    std::string key;
  };
  std::vector<Frame> stack;
  std::string duplicate;
  bool tooDeep = false;
  const auto pathOf = [&](std::size_t frames) {
    std::string path;
    for (std::size_t i = 0; i < frames; ++i) {
      path += '/';
      path += stack[i].array ? std::to_string(stack[i].index) : jsonPointerToken(stack[i].key);
    }
    return path;
  };
  const auto elementDone = [&] {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  const json::parser_callback_t callback = [&](int, json::parse_event_t event, json& parsed) {
    if (!duplicate.empty() || tooDeep) return false;  // refused anyway: keep nothing more
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (stack.size() >= kMaxJsonDepth) {
          tooDeep = true;
          return false;
        }
        stack.push_back(Frame{event == json::parse_event_t::array_start, 0, {}, {}});
        break;
      case json::parse_event_t::key: {
        auto& top = stack.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) duplicate = pathOf(stack.size());
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        elementDone();
        break;
      case json::parse_event_t::value: elementDone(); break;
    }
    return true;
  };
  json document;
  try {
    document = json::parse(text.begin(), text.end(), callback);
  } catch (const json::parse_error& e) {
    // "parse error at line L, column C: ..."
    notJson(file, withoutPrefix(e.what()));
  } catch (const json::out_of_range&) {
    // 406: a number that does not fit a double (the library says "number overflow parsing").
    const std::size_t at = locateTrouble(text, false);
    if (at == std::string_view::npos) notJson(file, "expected finite numbers, got a number beyond the range of a double");
    std::size_t end = at;
    while (end < text.size() && end - at < 40 && std::strchr("+-.0123456789eE", text[end]) != nullptr) ++end;
    notJson(file, "at " + lineAndColumn(text, at) + ": expected a finite number, got " +
                      std::string(text.substr(at, end - at)) + " (a number beyond the range of a double)");
  } catch (const json::exception& e) {
    notJson(file, withoutPrefix(e.what()));
  }
  if (tooDeep) {
    const std::size_t at = locateTrouble(text, true);
    notJson(file, (at == std::string_view::npos ? std::string() : "at " + lineAndColumn(text, at) + ": ") +
                      "expected arrays and objects nested at most " + std::to_string(kMaxJsonDepth) +
                      " deep, got deeper nesting");
  }
  if (!duplicate.empty())
    throw InputError(file + ": " + duplicate + ": key given twice in the same object (JSON keeps only one; remove the other)");
  return document;
}

json readStrictJsonFile(const std::string& path) {
  // Only a regular file, never blocking on open, and at most kMaxJsonFileBytes of it.
  const int fd = detail::openRegularFile(path);
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(path + ": cannot read: " + std::strerror(error));
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > kMaxJsonFileBytes) {
      ::close(fd);
      throw InputError(path + ": expected a JSON file of at most " + std::to_string(kMaxJsonFileBytes >> 20) +
                       " MiB, got a larger one");
    }
    text.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return parseStrictJson(text, path);
}

}  // namespace mbobs
