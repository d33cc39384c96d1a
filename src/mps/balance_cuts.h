// Sub-domain cuts of equal weight along one box dimension, for fix
// mps/balance (doc/fix_mps_balance.rst): the arithmetic of moving the cuts
// the way LAMMPS's `balance shift` does, from a weight histogram that the
// host sums over all ranks.
#pragma once

#include <vector>

namespace mps {

// Cuts as fractions of the box length: parts + 1 values, the first 0 and the
// last 1, so that slab k, [cuts[k], cuts[k+1]), holds 1/parts of the weight
// in `histogram` (equal bins over [0, 1); weight inside a bin taken as
// spread evenly over it).  Every slab is at least min_width wide (a
// fraction; lowered to 1/parts where the length cannot hold that many), so
// that ghosts still come from the next rank only.  No weight at all gives
// equal slabs.
std::vector<double> equal_weight_cuts(const std::vector<double> &histogram, int parts,
                                      double min_width);

// Cuts limited to the sub-domains next to them: new cut k within [old k-1,
// old k+1], so that every atom's new rank is its old one or a neighbour and
// the host's ordinary exchange moves it.  Keeps the order and a minimum
// width the old cuts had.
void limit_to_neighbours(std::vector<double> &cuts, const std::vector<double> &old_cuts);

// The slab k of cuts with cuts[k] <= f < cuts[k + 1], clamped to the first
// and last slab (an atom on or past a box face).
int slab_of(const std::vector<double> &cuts, double f);

// The bin of histogram of `bins` bins that a fraction f of the box length
// falls in, f clamped to [0, 1].
int histogram_bin(double f, int bins);

// Imbalance factor: the largest weight of a part over the mean (1 = even;
// 1 for no weight).
double imbalance_factor(double largest, double total, int parts);

}  // namespace mps
