#include "mbobs/plugin.hpp"

namespace mbobs {

const char* toString(PluginKind kind) {
  switch (kind) {
    case PluginKind::model: return "model";
    case PluginKind::sensor: return "sensor";
    case PluginKind::filter: return "filter";
  }
  return "unknown";
}

}  // namespace mbobs
