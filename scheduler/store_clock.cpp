#include "scheduler/store_clock.h"

#include <chrono>

namespace rheo {

double SystemClock::now() const {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

}  // namespace rheo
