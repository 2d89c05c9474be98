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

template <typename T>
std::string CommaList(const std::vector<T>& values) {
  std::ostringstream s;
  for (size_t i = 0; i < values.size(); ++i) s << (i ? "," : "") << values[i];
  return s.str();
}
template std::string CommaList(const std::vector<std::string>&);
template std::string CommaList(const std::vector<double>&);

std::vector<std::string> SplitCommaList(const std::string& comma_separated) {
  std::vector<std::string> out;
  std::stringstream in(comma_separated);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace restock
