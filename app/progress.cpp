#include "app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>

namespace magbeads::app {

namespace {

std::string fmt_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

class ProgressBar {
 public:
  explicit ProgressBar(std::ostream& out) : out_(out), tty_(isatty(2) == 1) {}

  void update(const sim::RunProgress& p) {
    const double el = p.elapsed;
    if (!p.final && el - last_ < (tty_ ? 0.25 : 5.0)) return;
    const double rate = el > 0 ? static_cast<double>(p.steps) / el : 0.0;
    const double frac = p.t_end > 0 ? std::min(1.0, p.t / p.t_end) : 1.0;
    const double eta = frac > 0 ? el * (1.0 - frac) / frac : INFINITY;
    std::ostringstream line;
    line << std::fixed << std::setprecision(3) << "t = " << p.t << " / " << p.t_end << " s  " << std::setprecision(0)
         << rate << " steps/s  ETA " << fmt_duration(eta);
    if (tty_) {
      const int width = 30, fill = static_cast<int>(frac * width);
      out_ << "\r[" << std::string(fill, '#') << std::string(width - fill, '.') << "] " << line.str() << "   "
           << (p.final ? "\n" : "") << std::flush;
    } else {
      out_ << line.str() << "\n" << std::flush;
    }
    last_ = el;
  }

 private:
  std::ostream& out_;
  bool tty_;
  double last_ = 0.0;  // elapsed time of the last line drawn [s]
};

}  // namespace

std::function<void(const sim::RunProgress&)> progress_bar(std::ostream& out) {
  auto bar = std::make_shared<ProgressBar>(out);
  return [bar](const sim::RunProgress& p) { bar->update(p); };
}

}  // namespace magbeads::app
