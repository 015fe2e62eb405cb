#include <millsim/scenario.hpp>

#include <cmath>

namespace millsim {

std::int64_t TimeSettings::steps(double start) const {
  return static_cast<std::int64_t>(std::llround(std::ceil((end - start) / dt - 1e-9)));
}

}  // namespace millsim
