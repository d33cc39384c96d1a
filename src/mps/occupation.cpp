#include "mps/occupation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mps {

namespace {

// integral of sqrt(r^2 - t^2) dt from 0 to u, |u| <= r
double chord_primitive(double r, double u)
{
  u = std::max(-r, std::min(r, u));
  return 0.5 * (u * std::sqrt(std::max(0.0, r * r - u * u)) + r * r * std::asin(u / r));
}

// half-chord of the circle at abscissa t
double half_chord(double r, double t)
{
  return std::sqrt(std::max(0.0, r * r - t * t));
}

// abscissas in (a, b) where the half-chord equals |c|: the integrand's kinks
void add_kinks(double r, double c, double a, double b, std::vector<double> &cuts)
{
  if (std::fabs(c) >= r) return;
  const double t = std::sqrt(r * r - c * c);
  for (double s : {-t, t})
    if (s > a && s < b) cuts.push_back(s);
}

}  // namespace

// The chord at abscissa t spans [-h, h], h = sqrt(r^2 - t^2); clipped to
// [y0, y1] its length is min(y1, h) - max(y0, -h).  Between consecutive
// kinks (h = |y0|, h = |y1|) each bound is either the constant or +-h, so
// each piece integrates in closed form with chord_primitive.
double disc_rectangle_area(double r, double x0, double x1, double y0, double y1)
{
  const double a = std::max(x0, -r), b = std::min(x1, r);
  if (a >= b || y0 >= y1 || y0 >= r || y1 <= -r) return 0.0;
  std::vector<double> cuts = {a, b};
  add_kinks(r, y0, a, b, cuts);
  add_kinks(r, y1, a, b, cuts);
  std::sort(cuts.begin(), cuts.end());
  double area = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double lo = cuts[k], hi = cuts[k + 1];
    if (hi <= lo) continue;
    const double h = half_chord(r, 0.5 * (lo + hi));
    const bool top_is_chord = h < y1, bottom_is_chord = -h > y0;
    const double top = top_is_chord ? h : y1, bottom = bottom_is_chord ? -h : y0;
    if (top <= bottom) continue;   // the chord misses the rectangle on this piece
    const double chord_integral = chord_primitive(r, hi) - chord_primitive(r, lo);
    area += (top_is_chord ? chord_integral : y1 * (hi - lo)) -
            (bottom_is_chord ? -chord_integral : y0 * (hi - lo));
  }
  return area;
}

double ball_box_volume(double r, double x0, double x1, double y0, double y1, double z0,
                       double z1)
{
  const double a = std::max(x0, -r), b = std::min(x1, r);
  if (a >= b) return 0.0;
  // the cross-section at x is the disc of radius rho(x) = sqrt(r^2 - x^2) in
  // the rectangle; it has kinks where rho crosses |y_k|, |z_k| and the
  // distances to the rectangle's corners
  std::vector<double> cuts = {a, b};
  for (double y : {y0, y1}) add_kinks(r, y, a, b, cuts);
  for (double z : {z0, z1}) add_kinks(r, z, a, b, cuts);
  for (double y : {y0, y1})
    for (double z : {z0, z1}) add_kinks(r, std::hypot(y, z), a, b, cuts);
  add_kinks(r, 0.0, a, b, cuts);   // rho'(x) is unbounded at x = +-r
  std::sort(cuts.begin(), cuts.end());
  // The cross-section has square-root kinks at the piece ends (it grows like
  // sqrt(x - x_k) or (x - x_k)^(3/2)); x = lo + (hi - lo)(3t^2 - 2t^3) turns
  // them smooth in t, and 16-point Gauss-Legendre on halves of each piece
  // integrates the rest to round-off.
  static const double node[8] = {0.0950125098376375, 0.2816035507792589, 0.4580167776572274,
                                 0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                 0.9445750230732326, 0.9894009349916499};
  static const double weight[8] = {0.1894506104550686, 0.1826034150449236, 0.1691565193950026,
                                   0.1495959888165768, 0.1246289712555340, 0.0951585116824926,
                                   0.0622535239386477, 0.0271524594117540};
  double volume = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double lo = cuts[k], hi = cuts[k + 1];
    if (hi <= lo) continue;
    for (int half_piece = 0; half_piece < 2; ++half_piece) {
      const double t0 = 0.5 * half_piece;
      for (int n = 0; n < 8; ++n)
        for (double s : {-1.0, 1.0}) {
          const double t = t0 + 0.25 * (1.0 + s * node[n]);
          const double x = lo + (hi - lo) * t * t * (3.0 - 2.0 * t);
          const double dxdt = (hi - lo) * 6.0 * t * (1.0 - t);
          volume += 0.25 * weight[n] * dxdt *
                    disc_rectangle_area(half_chord(r, x), y0, y1, z0, z1);
        }
    }
  }
  return volume;
}

double occupation_rate(const double q[3], double radius, double l0, int dimension)
{
  const double h = 0.5 * l0, r2 = radius * radius;
  // quick answers: the cell wholly inside or outside (q: cell centre
  // relative to the sphere's)
  double far2 = 0.0, near2 = 0.0;
  for (int d = 0; d < dimension; ++d) {
    const double lo = q[d] - h, hi = q[d] + h;
    far2 += std::max(lo * lo, hi * hi);
    const double n = lo > 0.0 ? lo : (hi < 0.0 ? -hi : 0.0);
    near2 += n * n;
  }
  if (far2 <= r2) return 1.0;
  if (near2 >= r2) return 0.0;
  const double cell = dimension == 2 ? l0 * l0 : l0 * l0 * l0;
  const double inside =
      dimension == 2
          ? disc_rectangle_area(radius, q[0] - h, q[0] + h, q[1] - h, q[1] + h)
          : ball_box_volume(radius, q[0] - h, q[0] + h, q[1] - h, q[1] + h, q[2] - h, q[2] + h);
  return std::min(1.0, std::max(0.0, inside / cell));
}

}  // namespace mps
