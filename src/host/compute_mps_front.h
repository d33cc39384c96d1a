// compute mps/front: leading edge of a group within a band (doc/compute_mps_front.rst).
#pragma once

#include "host/compat.h"

namespace LAMMPS_NS {

class ComputeMPSFront : public Compute {
 public:
  ComputeMPSFront(MPSDEM_COMPUTE_CTOR_ARGS);
  void init() override {}
  double compute_scalar() override;

 private:
  double lo_ = 0.0, hi_ = 0.0;
  int along_ = 0, band_ = 1;
};

}  // namespace LAMMPS_NS
