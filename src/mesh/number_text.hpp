// A number as error messages of the grid code print it: enough digits to
// tell the bad value apart from the limit it broke.
#pragma once

#include <sstream>
#include <string>

namespace sdeu {

inline std::string number_text(double v, int digits = 10) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

} // namespace sdeu
