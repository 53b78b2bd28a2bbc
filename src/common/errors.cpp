// Out-of-line destructors anchor the exception types' vtables in libperceptive, so that a throw in one
// shared object is caught by type in another.
#include "perceptive/common/errors.hpp"

namespace perceptive {
ConfigError::~ConfigError() = default;
ModelError::~ModelError() = default;
}  // namespace perceptive
