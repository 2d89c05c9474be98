#include "core/common/number_text.h"

#include <iomanip>
#include <sstream>

namespace restock {

std::string Fixed(double value, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

std::string Percent(double rate, int digits) { return Fixed(100 * rate, digits) + "%"; }

}  // namespace restock
