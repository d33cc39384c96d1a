// Errors raised by the numerics.  The host layer turns them into
// error->one/all calls, so the message must name the cause and the fix.
#pragma once

#include <stdexcept>
#include <string>

namespace mps {

class Error : public std::runtime_error {
 public:
  // collective: every rank raises the same error at the same point (a global
  // decision such as a diverged solve), so the host can stop cleanly with
  // error->all instead of aborting from one rank.
  explicit Error(const std::string &what, bool collective = false)
      : std::runtime_error(what), collective_(collective) {}
  bool collective() const { return collective_; }

 private:
  bool collective_;
};

}  // namespace mps
