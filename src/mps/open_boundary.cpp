#include "mps/open_boundary.h"

#include <algorithm>
#include <cmath>

namespace mps {

namespace {
const char *const FACE_NAMES[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
// share of l0 that rounding of the buffer's motion may leave a layer short
constexpr double LAYER_TOL = 1e-6;
}  // namespace

bool parse_face(const std::string &name, OpenFace &face)
{
  for (int k = 0; k < 6; ++k)
    if (name == FACE_NAMES[k]) {
      face.dim = k / 2;
      face.side = k % 2;
      return true;
    }
  return false;
}

const char *face_name(const OpenFace &face)
{
  return FACE_NAMES[2 * face.dim + face.side];
}

double ramped_speed(double speed, double t_ramp, double t)
{
  if (t_ramp <= 0.0 || t >= t_ramp) return speed;
  return t <= 0.0 ? 0.0 : speed * t / t_ramp;
}

int InflowLattice::layers_due(double s_first) const
{
  if (l0 <= 0.0) return 0;
  const double free = (s_first - s_create) / l0 + LAYER_TOL;
  return free < 1.0 ? 0 : static_cast<int>(std::floor(free));
}

int count_layers(const double *s, int n, double s_min, double l0, double tol, double *bad)
{
  int top = -1;
  for (int i = 0; i < n; ++i) {
    const double k = (s[i] - s_min) / l0;
    const double nearest = std::round(k);
    if (std::fabs(k - nearest) > tol) {
      if (bad) *bad = s[i];
      return -1;
    }
    top = std::max(top, static_cast<int>(nearest));
  }
  return top + 1;
}

double outlet_shift(double sum_in, double len_in, double sum_out, long n_out, double len_out)
{
  if (n_out <= 0 || len_in <= 0.0) return 0.0;
  const double target = sum_in * len_out / len_in;
  return (target - sum_out) / static_cast<double>(n_out);
}

}  // namespace mps
