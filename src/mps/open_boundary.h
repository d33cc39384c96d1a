// Open boundaries of an MPS channel (dissertation 5.3.2): the inflow buffer
// that advances on the lattice at a ramped speed, and the volume-conserving
// outlet, eq. 5.3.2 (sum of the inflow velocities = sum of the outflow
// velocities).  No host header: fix mps/open hands over box faces, depths and
// sums.
#pragma once

#include <string>

namespace mps {

// A face of the box: dimension 0..2, side 0 (lo) or 1 (hi).
struct OpenFace {
  int dim = 0;
  int side = 0;
  // distance of x inside the box from the face (negative: beyond it)
  double depth(const double *x, const double *boxlo, const double *boxhi) const
  {
    return side == 0 ? x[dim] - boxlo[dim] : boxhi[dim] - x[dim];
  }
  // the coordinate along dim of a point at depth s
  double coordinate(double s, const double *boxlo, const double *boxhi) const
  {
    return side == 0 ? boxlo[dim] + s : boxhi[dim] - s;
  }
  // +1 when the inward normal points along +dim
  double inward() const { return side == 0 ? 1.0 : -1.0; }
  bool operator==(const OpenFace &o) const { return dim == o.dim && side == o.side; }
};

// "xlo" ... "zhi"; false for anything else
bool parse_face(const std::string &name, OpenFace &face);
const char *face_name(const OpenFace &face);

// Inflow speed at time t: U t / t_ramp during the start-up, then U
// (dissertation 5.3.2.1: "a slow velocity initially, increased by degrees
// within the first 0.5 s").  t_ramp = 0: U from the start.
double ramped_speed(double speed, double t_ramp, double t);

// The inflow buffer: `layers` lattice layers of spacing l0, the upstream one
// at depth s_first from the face.  A new layer enters at the creation depth
// s_create whenever the upstream layer has advanced l0 beyond it; the layer
// it pushes past the buffer's length becomes fluid, so the buffer always
// holds the same number of layers (and the inflow sum of eq. 5.3.2 changes
// only with the speed).
struct InflowLattice {
  double l0 = 0.0;
  double s_create = 0.0;
  int layers = 0;
  // layers to create when the upstream layer sits at s_first (0 while it
  // has not advanced a full spacing); tol absorbs the rounding of x += u dt
  int layers_due(double s_first) const;
  // depth of the n-th new layer (n = 1 next to the current upstream one)
  double new_layer_depth(double s_first, int n) const { return s_first - n * l0; }
  // particles deeper than this leave the buffer once its upstream layer is at s_first
  double release_depth(double s_first) const { return s_first + (layers - 0.5) * l0; }
  double length() const { return layers * l0; }
};

// Layers of spacing l0 among depths s[0..n): the number of layers, or -1 with
// the offending depth in *bad when a depth lies farther than tol l0 from
// the lattice s_min + k l0.
int count_layers(const double *s, int n, double s_min, double l0, double tol, double *bad);

// Eq. 5.3.2 with zone lengths: the outflow buffer's normal velocities are all
// shifted by the same amount so that
//   sum_J u_j / len_out = sum_I u_i / len_in,
// i.e. particles leave through the outlet at the rate the inlet creates them
// (equal lengths give the dissertation's sum_I u_i = sum_J u_j).  A uniform
// shift is the smallest change (least squares) that meets the condition and
// keeps the profile that reaches the outlet.  Returns the shift; 0 when the
// outflow buffer is empty.
double outlet_shift(double sum_in, double len_in, double sum_out, long n_out, double len_out);

}  // namespace mps
