// compute mps/force: force and moment of the fluid on a group of wall and
// dummy particles (doc/compute_mps_force.rst).
#pragma once

#include "host/compat.h"

#include <memory>
#include <string>

namespace LAMMPS_NS {

class ComputeMPSForce : public Compute {
 public:
  ComputeMPSForce(MPSDEM_COMPUTE_CTOR_ARGS);
  void init() override;
  void compute_vector() override;

 private:
  class Tally;
  void centroid(double c[3]);

  std::string fix_id_;
  bool origin_given_ = false;
  double origin_[3] = {0.0, 0.0, 0.0};
  std::shared_ptr<Tally> tally_;
  double values_[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
};

}  // namespace LAMMPS_NS
