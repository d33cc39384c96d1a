// fix mps/balance: host glue.  Each moving dimension gets a weight
// histogram summed over all ranks; src/mps/balance_cuts turns it into cuts
// of equal weight, which become the host's split fractions.  A cut moves
// at most across the sub-domains next to it, so that the host's own
// exchange takes every atom to its new rank.
#include "host/fix_mps_balance.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "host/fix_mps.h"
#include "host/keywords.h"
#include "mps/balance_cuts.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using mpsdem::format;

namespace {
enum { VEC_BEFORE, VEC_REBALANCES, VEC_SIZE };
constexpr int BINS_PER_PART = 2048;   // cut resolution: box length / (parts * 2048)
constexpr int MAX_BINS = 1 << 16;
}  // namespace

FixMPSBalance::FixMPSBalance(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg < 6)
    error->all(FLERR, "fix mps/balance needs Nevery, a threshold and the dimensions whose cuts "
                      "move: fix ID all mps/balance 100 1.05 x weight group 2 wall 0.2 dummy 0.1");
  parse_arguments(narg, arg);
  if (domain->triclinic)
    error->all(FLERR, "fix mps/balance needs an orthogonal box (it moves the planes of the "
                      "processor grid)");

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = VEC_SIZE;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  force_reneighbor = 1;   // a rebalancing step must reneighbour: atoms change ranks
  next_reneighbor = -1;
  mpsdem::declare_moving_subdomains(this);
}

void FixMPSBalance::parse_arguments(int narg, char **arg)
{
  mpsdem::Keywords kw(error, "fix mps/balance");
  every_ = kw.integer("Nevery", arg[3]);
  if (every_ < 0) kw.fail("Nevery must be 0 (balance once, at the start of each run) or positive");
  threshold_ = kw.in_range("threshold", arg[4], 1.0, INFINITY, false, false,
                           "(the largest rank's weight over the mean; 1.0 = always rebalance)");
  const char *dims = arg[5];
  if (!*dims || std::strspn(dims, "xyz") != std::strlen(dims))
    kw.fail(format("dimensions '%s': give x, y, z or a combination such as xy", dims));
  for (const char *c = dims; *c; ++c) {
    const int d = *c - 'x';
    if (moves_[d]) kw.fail(format("dimensions '%s': %c is given twice", dims, *c));
    if (d >= domain->dimension)
      kw.fail(format("dimensions '%s': a %dD run has no %c cuts", dims, domain->dimension, *c));
    moves_[d] = true;
  }
  // one keyword, of variable length: weight group N group1 w1 ... groupN wN
  for (int i = 6; i < narg;) {
    if (std::strcmp(arg[i], "weight") != 0)
      kw.fail(format("unknown keyword '%s'; the only keyword is 'weight group N group1 w1 ...'",
                     arg[i]));
    if (i + 2 >= narg || std::strcmp(arg[i + 1], "group") != 0)
      kw.fail("weight: give 'weight group N group1 w1 ... groupN wN'");
    const int n = kw.integer("weight group count", arg[i + 2]);
    if (n < 1 || i + 3 + 2 * n > narg)
      kw.fail(format("weight group %s: N must be at least 1 and N pairs of group and weight "
                     "must follow", arg[i + 2]));
    for (int k = 0; k < n; ++k) {
      const char *name = arg[i + 3 + 2 * k];
      const int g = group->find(name);
      if (g < 0)
        kw.fail(format("weight group: group '%s' does not exist; define it before the fix", name));
      weight_bits_.push_back(group->bitmask[g]);
      weight_values_.push_back(kw.in_range("weight", arg[i + 4 + 2 * k], 0.0, INFINITY, false,
                                           false, "(relative cost of a particle of the group)"));
    }
    i += 3 + 2 * n;
  }
}

int FixMPSBalance::setmask()
{
  return PRE_EXCHANGE;
}

void FixMPSBalance::init()
{
  if (mpsdem::tiled_layout(comm))
    error->all(FLERR, "fix mps/balance moves the cuts of a processor grid, but 'balance rcb' or "
                      "'comm_style tiled' replaced the grid; use 'balance ... shift' or drop them");
  bool any = false;
  for (int d = 0; d < 3; ++d) any = any || (moves_[d] && comm->procgrid[d] > 1);
  if (!any && comm->nprocs > 1 && comm->me == 0)
    error->warning(FLERR, format("fix mps/balance: the processor grid is %d by %d by %d, with one "
                                 "rank along every dimension given; no cut moves (see "
                                 "'processors')", comm->procgrid[0], comm->procgrid[1],
                                 comm->procgrid[2]).c_str());
}

// Before the run's first exchange, so that the run starts balanced.
void FixMPSBalance::setup_pre_exchange()
{
  rebalance();
  schedule();
}

void FixMPSBalance::pre_exchange()
{
  if (every_ == 0 || update->ntimestep != next_reneighbor) return;
  rebalance();
  schedule();
}

void FixMPSBalance::schedule()
{
  next_reneighbor = every_ > 0 ? (update->ntimestep / every_) * every_ + every_ : -1;
}

double FixMPSBalance::weight_of(int i) const
{
  double w = 1.0;
  const int mask = atom->mask[i];
  for (size_t k = 0; k < weight_bits_.size(); ++k)
    if (mask & weight_bits_[k]) w = weight_values_[k];
  return w;
}

double FixMPSBalance::imbalance() const
{
  double mine = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) mine += weight_of(i);
  double largest = 0.0, total = 0.0;
  MPI_Allreduce(&mine, &largest, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&mine, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return mps::imbalance_factor(largest, total, comm->nprocs);
}

// The imbalance the current cuts give once every atom has gone to the rank
// whose sub-domain holds it (the host's exchange, right after).
double FixMPSBalance::imbalance_after_move() const
{
  const int *grid = comm->procgrid;
  std::vector<double> mine(static_cast<std::size_t>(grid[0]) * grid[1] * grid[2], 0.0);
  std::vector<double> all(mine.size(), 0.0);
  const std::vector<double> splits[3] = {
      std::vector<double>(comm->xsplit, comm->xsplit + grid[0] + 1),
      std::vector<double>(comm->ysplit, comm->ysplit + grid[1] + 1),
      std::vector<double>(comm->zsplit, comm->zsplit + grid[2] + 1)};
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; ++i) {
    int cell[3];
    for (int d = 0; d < 3; ++d)
      cell[d] = mps::slab_of(splits[d], (x[i][d] - domain->boxlo[d]) / domain->prd[d]);
    mine[cell[0] + grid[0] * (cell[1] + static_cast<std::size_t>(grid[1]) * cell[2])] +=
        weight_of(i);
  }
  MPI_Allreduce(mine.data(), all.data(), static_cast<int>(all.size()), MPI_DOUBLE, MPI_SUM, world);
  double largest = 0.0, total = 0.0;
  for (double w : all) {
    largest = std::max(largest, w);
    total += w;
  }
  return mps::imbalance_factor(largest, total, comm->nprocs);
}

// Slabs no thinner than the ghost reach, so that ghosts keep coming from
// the next rank: fix mps's re + skin, or the host's neighbour cutoff.
double FixMPSBalance::minimum_width(int dim) const
{
  double reach = neighbor->cutneighmax;
  for (int i = 0; i < modify->nfix; ++i)
    if (auto *fluid = dynamic_cast<FixMPS *>(modify->fix[i]))
      reach = std::max(reach, fluid->kernel_radius() + neighbor->skin);
  return reach / domain->prd[dim];
}

void FixMPSBalance::rebalance()
{
  before_ = imbalance();
  after_ = before_;
  if (comm->nprocs == 1 || before_ <= threshold_) return;

  bool moved = false;
  for (int d = 0; d < domain->dimension; ++d)
    if (moves_[d] && comm->procgrid[d] > 1) {
      move_cuts(d);
      moved = true;
    }
  if (!moved) return;
  // the host's exchange, right after all pre_exchange calls, moves the atoms
  // (each at most to a neighbouring rank): a fix that packs per-atom state
  // from the neighbour lists there (contact histories) still sees them
  // where its lists do
  mpsdem::set_nonuniform_layout(comm);
  domain->set_local_box();
  after_ = imbalance_after_move();
  ++rebalances_;
}

void FixMPSBalance::move_cuts(int dim)
{
  const int parts = comm->procgrid[dim];
  const int bins = std::min(MAX_BINS, BINS_PER_PART * parts);
  std::vector<double> mine(bins, 0.0), all(bins, 0.0);
  const double lo = domain->boxlo[dim], length = domain->prd[dim];
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; ++i)
    mine[mps::histogram_bin((x[i][dim] - lo) / length, bins)] += weight_of(i);
  MPI_Allreduce(mine.data(), all.data(), bins, MPI_DOUBLE, MPI_SUM, world);

  std::vector<double> cuts = mps::equal_weight_cuts(all, parts, minimum_width(dim));
  double *split = dim == 0 ? comm->xsplit : dim == 1 ? comm->ysplit : comm->zsplit;
  mps::limit_to_neighbours(cuts, std::vector<double>(split, split + parts + 1));
  for (int k = 0; k <= parts; ++k) split[k] = cuts[k];
}

double FixMPSBalance::compute_scalar()
{
  return after_;
}

double FixMPSBalance::compute_vector(int n)
{
  if (n == VEC_BEFORE) return before_;
  return static_cast<double>(rebalances_);
}
