// fix mps/balance: moves the sub-domain cuts of the processor grid so that
// every rank holds the same weight of particles (doc/fix_mps_balance.rst).
// LAMMPS's `balance shift` for both hosts; LIGGGHTS has no balancer.
#pragma once

#include "host/compat.h"

#include <vector>

namespace LAMMPS_NS {

class FixMPSBalance : public Fix {
 public:
  FixMPSBalance(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  void parse_arguments(int narg, char **arg);
  double weight_of(int i) const;
  double imbalance() const;
  double imbalance_after_move() const;
  double minimum_width(int dim) const;
  void rebalance();
  void move_cuts(int dim);
  void schedule();

  int every_ = 0;              // steps between rebalancings, 0 = at setup only
  double threshold_ = 1.0;     // rebalance when the imbalance factor exceeds it
  bool moves_[3] = {false, false, false};   // which dimensions' cuts move
  std::vector<int> weight_bits_;            // weight group: last listed group wins
  std::vector<double> weight_values_;

  // global values for the thermo output
  double before_ = 1.0, after_ = 1.0;   // imbalance factors around the last check
  long rebalances_ = 0;
};

}  // namespace LAMMPS_NS
