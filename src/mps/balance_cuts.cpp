#include "mps/balance_cuts.h"

#include <algorithm>

namespace mps {

std::vector<double> equal_weight_cuts(const std::vector<double> &histogram, int parts,
                                      double min_width)
{
  std::vector<double> cuts(parts + 1);
  for (int k = 0; k <= parts; ++k) cuts[k] = static_cast<double>(k) / parts;
  const int bins = static_cast<int>(histogram.size());
  double total = 0.0;
  for (double w : histogram) total += w;
  if (parts < 2 || bins == 0 || !(total > 0.0)) return cuts;

  // walk the cumulative weight once; cut k sits where it reaches k/parts of
  // the total, interpolated inside its bin
  int k = 1;
  double below = 0.0;   // weight of the bins before bin b
  for (int b = 0; b < bins && k < parts; ++b) {
    const double in_bin = histogram[b];
    while (k < parts && below + in_bin >= total * k / parts) {
      const double share = in_bin > 0.0 ? (total * k / parts - below) / in_bin : 0.0;
      cuts[k] = (b + std::clamp(share, 0.0, 1.0)) / bins;
      ++k;
    }
    below += in_bin;
  }
  for (; k < parts; ++k) cuts[k] = 1.0;   // round-off left the last cuts unplaced

  // minimum width: push cuts right from the left end, then left from the
  // right end; with parts * width <= 1 both hold afterwards
  const double width = std::min(min_width, 1.0 / parts);
  for (int j = 1; j < parts; ++j) cuts[j] = std::max(cuts[j], cuts[j - 1] + width);
  for (int j = parts - 1; j >= 1; --j) cuts[j] = std::min(cuts[j], cuts[j + 1] - width);
  return cuts;
}

void limit_to_neighbours(std::vector<double> &cuts, const std::vector<double> &old_cuts)
{
  const std::size_t parts = cuts.size() - 1;
  for (std::size_t k = 1; k < parts; ++k)
    cuts[k] = std::clamp(cuts[k], old_cuts[k - 1], old_cuts[k + 1]);
}

int slab_of(const std::vector<double> &cuts, double f)
{
  const int parts = static_cast<int>(cuts.size()) - 1;
  const int k = static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), f) - cuts.begin()) - 1;
  return std::clamp(k, 0, parts - 1);
}

int histogram_bin(double f, int bins)
{
  const int b = static_cast<int>(f * bins);
  return std::clamp(b, 0, bins - 1);
}

double imbalance_factor(double largest, double total, int parts)
{
  if (!(total > 0.0)) return 1.0;
  return largest * parts / total;
}

}  // namespace mps
