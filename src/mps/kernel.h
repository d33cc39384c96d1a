// Weight functions of MPS (SCHEMES.md section 1.1 and section 5).
#pragma once

namespace mps {

enum class KernelType { Traditional, Wendland };

const char *kernel_name(KernelType type);
// Parses "traditional" or "wendland"; returns false for anything else.
bool parse_kernel(const char *name, KernelType &type);

class Kernel {
 public:
  Kernel(KernelType type, double re) : type_(type), re_(re) {}

  KernelType type() const { return type_; }
  double re() const { return re_; }

  // w(r), zero for r >= re; the traditional kernel is singular at r = 0.
  double w(double r) const;
  // dw/dr and d^2w/dr^2 for 0 < r < re, zero outside.
  double dw(double r) const;
  double d2w(double r) const;

 private:
  KernelType type_;
  double re_;
};

}  // namespace mps
