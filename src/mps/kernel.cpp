#include "mps/kernel.h"

#include <cstring>

namespace mps {

const char *kernel_name(KernelType type)
{
  return type == KernelType::Wendland ? "wendland" : "traditional";
}

bool parse_kernel(const char *name, KernelType &type)
{
  if (std::strcmp(name, "traditional") == 0) { type = KernelType::Traditional; return true; }
  if (std::strcmp(name, "wendland") == 0) { type = KernelType::Wendland; return true; }
  return false;
}

// SCHEMES.md 1.1: w = re/r - 1.  Section 5: w = (1-q)^4 (1+4q), q = r/re
// (the dissertation's eq. 6.3.1 with alpha_D = 1 and re = 2h).
double Kernel::w(double r) const
{
  if (r >= re_) return 0.0;
  if (type_ == KernelType::Traditional) return re_ / r - 1.0;
  const double q = r / re_, a = 1.0 - q;
  return a * a * a * a * (1.0 + 4.0 * q);
}

double Kernel::dw(double r) const
{
  if (r >= re_) return 0.0;
  if (type_ == KernelType::Traditional) return -re_ / (r * r);
  const double q = r / re_, a = 1.0 - q;
  return -20.0 * q * a * a * a / re_;
}

double Kernel::d2w(double r) const
{
  if (r >= re_) return 0.0;
  if (type_ == KernelType::Traditional) return 2.0 * re_ / (r * r * r);
  const double q = r / re_, a = 1.0 - q;
  return -20.0 * a * a * (1.0 - 4.0 * q) / (re_ * re_);
}

}  // namespace mps
