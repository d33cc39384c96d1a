// compute mps/probe: kernel-interpolated pressure at a point (doc/compute_mps_probe.rst).
#pragma once

#include "host/compat.h"

namespace LAMMPS_NS {

class ComputeMPSProbe : public Compute {
 public:
  ComputeMPSProbe(MPSDEM_COMPUTE_CTOR_ARGS);
  void init() override;
  double compute_scalar() override;

 private:
  std::string fix_id_;
  class FixMPS *fix_ = nullptr;
  double point_[3] = {0.0, 0.0, 0.0};
};

}  // namespace LAMMPS_NS
