#include "core/config/validation.h"

#include <sstream>
#include <stdexcept>

namespace roverhm {

std::string InvalidFieldText(const std::string& prefix, const std::string& field, double value,
                             const std::string& allowed) {
  std::ostringstream os;
  if (!prefix.empty()) os << prefix << ".";
  os << field << " = " << value << " is invalid (allowed: " << allowed << ")";
  return os.str();
}

void ThrowInvalidField(const std::string& prefix, const std::string& field, double value,
                       const std::string& allowed) {
  throw std::invalid_argument(InvalidFieldText(prefix, field, value, allowed));
}

}  // namespace roverhm
