// Wall-clock seconds since construction (or the last restart): the stage times of summary.json.
#pragma once

#include <chrono>

namespace surge {

class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count(); }
  // The seconds so far, starting the count again from now.
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - begin_).count();
    begin_ = now;
    return elapsed;
  }

 private:
  std::chrono::steady_clock::time_point begin_ = std::chrono::steady_clock::now();
};

}  // namespace surge
