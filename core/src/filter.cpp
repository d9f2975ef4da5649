#include "mbobs/filter.hpp"

namespace mbobs {
Filter::~Filter() = default;
}  // namespace mbobs
