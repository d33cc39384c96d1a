#include "mps/pressure_solver.h"

#include <petscksp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "mps/error.h"

namespace mps {

struct PressureSolver::Impl {
  KSP ksp = nullptr;
  Mat A = nullptr;
  Vec b = nullptr, x = nullptr;
  int rows = -1;
  std::vector<PetscReal> history;   // residual norms of the current solve
};

static void check(PetscErrorCode ierr, const char *what)
{
  if (ierr == 0) return;
  const char *text = nullptr;
  PetscErrorMessage(ierr, &text, nullptr);
  throw Error(std::string("PETSc call failed: ") + what + " (" + (text ? text : "unknown") +
              "); rerun with -mps_ksp_view or another -mps_pc_type to diagnose");
}

// The arrays a matrix is made of, each row's columns sorted and repeated
// columns summed (a dummy linked to a wall adds to that wall's column), as
// PETSc's matrices made from arrays want them: the block of the columns this
// rank owns (local ids) and the rest (global ids; empty on one rank).
struct CsrArrays {
  std::vector<PetscInt> start_own, columns_own, start_other, columns_other;
  std::vector<PetscScalar> values_own, values_other;
};

// Adds column c with value v to the sorted row segment [first, end) of
// columns / values, summing a repeated column; returns the new end.  An
// insertion: rows hold ten to forty entries.
static PetscInt insert_sorted(PetscInt *columns, PetscScalar *values, PetscInt first, PetscInt end,
                              PetscInt c, PetscScalar v)
{
  PetscInt at = end;
  while (at > first && columns[at - 1] > c) --at;
  if (at > first && columns[at - 1] == c) {
    values[at - 1] += v;   // the order ADD_VALUES would sum in
    return end;
  }
  for (PetscInt m = end; m > at; --m) {
    columns[m] = columns[m - 1];
    values[m] = values[m - 1];
  }
  columns[at] = c;
  values[at] = v;
  return end + 1;
}

// Sorts, merges and (split: several ranks) splits the local rows in one
// pass; the rows owned are the global ids [lo, lo + n).  On one rank every
// column is owned, ghosts being periodic images of local atoms.
static void compress_rows(const SparseRows &rows, long lo, int n, bool split, CsrArrays &csr)
{
  const int count = rows.rows();
  // sizes first: growing the arrays entry by entry cost as much as the sort
  std::size_t other = 0;
  if (split)
    for (long c : rows.column) other += c < lo || c >= lo + n;
  csr.start_own.assign(count + 1, 0);
  csr.start_other.assign(split ? count + 1 : 0, 0);
  csr.columns_own.resize(rows.column.size() - other);
  csr.values_own.resize(rows.column.size() - other);
  csr.columns_other.resize(other);
  csr.values_other.resize(other);
  PetscInt own = 0, rest = 0;
  for (int i = 0; i < count; ++i) {
    const PetscInt own_first = own, rest_first = rest;
    for (int k = rows.start[i]; k < rows.start[i + 1]; ++k) {
      const long c = rows.column[k];
      if (!split || (c >= lo && c < lo + n))
        own = insert_sorted(csr.columns_own.data(), csr.values_own.data(), own_first, own,
                            static_cast<PetscInt>(c - lo), rows.value[k]);
      else
        rest = insert_sorted(csr.columns_other.data(), csr.values_other.data(), rest_first, rest,
                             static_cast<PetscInt>(c), rows.value[k]);
    }
    csr.start_own[i + 1] = own;
    if (split) csr.start_other[i + 1] = rest;
  }
  csr.columns_own.resize(own);
  csr.values_own.resize(own);
  csr.columns_other.resize(rest);
  csr.values_other.resize(rest);
}

static PetscErrorCode destroy_csr(void *arrays)
{
  delete static_cast<CsrArrays *>(arrays);
  return 0;
}

PressureSolver::PressureSolver(MPI_Comm comm, double rtol, int max_iterations, int reuse_steps,
                               long icc_below)
    : PressureSolver(comm, [&] {
        SolverOptions o;
        o.rtol = rtol;
        o.max_iterations = max_iterations;
        o.reuse_steps = reuse_steps;
        o.icc_below = icc_below;
        return o;
      }())
{
}

PressureSolver::PressureSolver(MPI_Comm comm, const SolverOptions &options)
    : comm_(comm), opt_(options), impl_(new Impl)
{
  create_ksp(-1);
}

// A KSP bound to one layout: rebuilt when the local sizes change, since a
// preconditioner (GAMG in particular) cannot be moved to another layout.
void PressureSolver::create_ksp(long global_rows)
{
  if (impl_->ksp) KSPDestroy(&impl_->ksp);
  check(KSPCreate(comm_, &impl_->ksp), "KSPCreate");
  check(KSPSetOptionsPrefix(impl_->ksp, opt_.prefix.c_str()), "KSPSetOptionsPrefix");
  // CG needs a symmetric matrix; BiCGStab takes any (DESIGN.md, step 4)
  check(KSPSetType(impl_->ksp, symmetric_ ? KSPCG : KSPBCGS), "KSPSetType");
  PC pc;
  check(KSPGetPC(impl_->ksp, &pc), "KSPGetPC");
  const bool small = global_rows >= 0 && global_rows < opt_.icc_below;
  int ranks = 1;
  MPI_Comm_size(comm_, &ranks);
  if (!opt_.pc.empty()) {
    check(PCSetType(pc, opt_.pc.c_str()), "PCSetType");
  } else if (!small) {
    check(PCSetType(pc, PCGAMG), "PCSetType");
  } else if (ranks == 1) {
    // ICC needs a symmetric matrix; ILU(1) takes the nonsymmetric ones
    check(PCSetType(pc, symmetric_ ? PCICC : PCILU), "PCSetType");
    check(PCFactorSetLevels(pc, 1), "PCFactorSetLevels");
    // reverse Cuthill-McKee: a narrower band, fewer iterations (doc/performance.md)
    check(PCFactorSetMatOrderingType(pc, MATORDERINGRCM), "PCFactorSetMatOrderingType");
  } else {
    // the blocks' type is an option of the sub-solvers, created in their
    // set-up: given as defaults that -mps_sub_pc_* on the command line keeps
    check(PCSetType(pc, PCBJACOBI), "PCSetType");
    PetscBool given = PETSC_FALSE;
    check(PetscOptionsHasName(nullptr, opt_.prefix.c_str(), "-sub_pc_type", &given),
          "PetscOptionsHasName");
    if (!given) {
      check(PetscOptionsSetValue(nullptr, option("sub_pc_type").c_str(), symmetric_ ? "icc" : "ilu"),
            "PetscOptionsSetValue");
      check(PetscOptionsSetValue(nullptr, option("sub_pc_factor_levels").c_str(), "1"),
            "PetscOptionsSetValue");
      check(PetscOptionsSetValue(nullptr, option("sub_pc_factor_mat_ordering_type").c_str(), "rcm"),
            "PetscOptionsSetValue");
    }
  }
  check(KSPSetTolerances(impl_->ksp, opt_.rtol, 1e-50, PETSC_DEFAULT, opt_.max_iterations),
        "KSPSetTolerances");
  check(KSPSetNormType(impl_->ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  check(KSPSetInitialGuessNonzero(impl_->ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
  check(KSPSetFromOptions(impl_->ksp), "KSPSetFromOptions");
  // the residual history goes into the message of a failed solve
  PetscInt max_it = opt_.max_iterations;
  check(KSPGetTolerances(impl_->ksp, nullptr, nullptr, nullptr, &max_it), "KSPGetTolerances");
  impl_->history.assign(static_cast<size_t>(max_it) + 1, 0.0);
  check(KSPSetResidualHistory(impl_->ksp, impl_->history.data(), max_it + 1, PETSC_TRUE),
        "KSPSetResidualHistory");
}

// Whether some row pins the pressure level: a Dirichlet row (free surface)
// or a row whose diagonal exceeds the sum of its off-diagonal couplings (a
// P = 0 wall or an SPP next to it).  Without one every row sums to zero and
// the constant vector is the null space of A (doc/theory.md, "flows without
// a free surface").
bool PressureSolver::anchored(const SparseRows &rows) const
{
  int local = 0;
  for (int i = 0; i < rows.rows() && !local; ++i) {
    double sum = 0.0, largest = 0.0;
    for (int k = rows.start[i]; k < rows.start[i + 1]; ++k) {
      sum += rows.value[k];
      largest = std::max(largest, std::fabs(rows.value[k]));
    }
    local = std::fabs(sum) > 1e-9 * largest;
  }
  int global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, comm_);
  return global != 0;
}

PressureSolver::~PressureSolver()
{
  if (impl_->A) MatDestroy(&impl_->A);
  if (impl_->b) VecDestroy(&impl_->b);
  if (impl_->x) VecDestroy(&impl_->x);
  if (impl_->ksp) KSPDestroy(&impl_->ksp);
  delete impl_;
}

void PressureSolver::set_symmetric(bool symmetric)
{
  if (symmetric == symmetric_) return;
  symmetric_ = symmetric;
  impl_->rows = -1;   // the next solve creates a KSP of the other type
}

void PressureSolver::set_preconditioner(const std::string &pc, long icc_below)
{
  if (pc == opt_.pc && icc_below == opt_.icc_below) return;
  opt_.pc = pc;
  opt_.icc_below = icc_below;
  impl_->rows = -1;   // the next solve creates the KSP anew
}

SolveReport PressureSolver::solve(const SparseRows &rows, std::vector<double> &p)
{
  SolveReport report;
  set_operator(rows, report);
  solve_one(rows.rhs, p, report);
  return report;
}

SolveReport PressureSolver::solve(const SparseRows &rows,
                                  const std::vector<const std::vector<double> *> &b,
                                  const std::vector<std::vector<double> *> &x)
{
  SolveReport report;
  set_operator(rows, report);
  SolveReport total = report;
  for (size_t c = 0; c < b.size(); ++c) {
    SolveReport one = report;   // the assembly and the reuse decision are shared
    solve_one(*b[c], *x[c], one);
    total.iterations += one.iterations;
    total.residual = std::max(total.residual, one.residual);
    total.solve_seconds += one.solve_seconds;
    total.reason = one.reason;
    total.reason_name = one.reason_name;
    if (!one.converged()) {
      total.diagnostics = one.diagnostics;
      break;
    }
  }
  return total;
}

// The matrix of the rows, the KSP for its layout and the preconditioner
// reuse decision; report gets the assembly time and whether A is singular.
void PressureSolver::set_operator(const SparseRows &rows, SolveReport &report)
{
  const double t_start = MPI_Wtime();
  const int n = rows.rows();
  const long lo = rows.first_row;

  // the whole local matrix in one call, sorted and merged here: inserting
  // row by row cost as much as building the rows (doc/performance.md)
  if (impl_->A) check(MatDestroy(&impl_->A), "MatDestroy");
  Mat &A = impl_->A;
  int ranks = 1;
  MPI_Comm_size(comm_, &ranks);
  // PETSc works in the arrays themselves; they live as long as the matrix
  // (a reused preconditioner keeps older matrices alive)
  std::unique_ptr<CsrArrays> owned(new CsrArrays);
  CsrArrays *csr = owned.get();
  compress_rows(rows, lo, n, ranks > 1, *csr);
  std::vector<PetscInt> &ds = csr->start_own, &dc = csr->columns_own;
  std::vector<PetscInt> &os = csr->start_other, &oc = csr->columns_other;
  std::vector<PetscScalar> &dv = csr->values_own, &ov = csr->values_other;
  // an empty array may be a null pointer, which PETSc reads as "none given"
  // (a rank without off-rank couplings, or without rows)
  auto pad = [](auto &part) { if (part.empty()) part.push_back(0); };
  pad(dc);
  pad(dv);
  if (ranks == 1) {
    check(MatCreateSeqAIJWithArrays(comm_, n, n, ds.data(), dc.data(), dv.data(), &A),
          "MatCreateSeqAIJWithArrays");
  } else {
    pad(oc);
    pad(ov);
    check(MatCreateMPIAIJWithSplitArrays(comm_, n, n, PETSC_DETERMINE, PETSC_DETERMINE,
                                         ds.data(), dc.data(), dv.data(), os.data(), oc.data(),
                                         ov.data(), &A), "MatCreateMPIAIJWithSplitArrays");
  }
  PetscContainer box;
  check(PetscContainerCreate(comm_, &box), "PetscContainerCreate");
  check(PetscContainerSetPointer(box, csr), "PetscContainerSetPointer");
  check(PetscContainerSetUserDestroy(box, destroy_csr), "PetscContainerSetUserDestroy");
  owned.release();   // the container frees the arrays from here on
  check(PetscObjectCompose(reinterpret_cast<PetscObject>(A), "mps_csr",
                           reinterpret_cast<PetscObject>(box)), "PetscObjectCompose");
  check(PetscContainerDestroy(&box), "PetscContainerDestroy");   // A holds it now
  check(MatSetOptionsPrefix(A, opt_.prefix.c_str()), "MatSetOptionsPrefix");
  // a pure-Neumann PPE (doc/theory.md, "flows without a free surface").
  // Symmetric A: solve on its range; the Krylov method works orthogonal to
  // the constants and the right-hand side loses its mean, its component
  // outside the range.  Nonsymmetric A (density forms, dummies that borrow
  // their walls' pressures): its left null vector is not the constant, so
  // the mean is removed and one pressure is pinned instead.
  const bool singular = !anchored(rows);
  if (singular && symmetric_) {
    MatNullSpace constants = nullptr;
    check(MatNullSpaceCreate(comm_, PETSC_TRUE, 0, nullptr, &constants), "MatNullSpaceCreate");
    check(MatSetNullSpace(A, constants), "MatSetNullSpace");
    check(MatSetTransposeNullSpace(A, constants), "MatSetTransposeNullSpace");
    check(MatNullSpaceDestroy(&constants), "MatNullSpaceDestroy");   // A holds it
  }
  const bool owns_row_0 = lo == 0 && n > 0;
  PetscScalar a00 = 0.0;
  if (singular && owns_row_0) {
    const PetscInt zero = 0;
    check(MatGetValues(A, 1, &zero, 1, &zero, &a00), "MatGetValues");
  }
  a00_ = a00;

  // a new local size on any rank (atoms migrated) needs a fresh KSP setup
  int changed = n != impl_->rows, any_changed = 0;
  MPI_Allreduce(&changed, &any_changed, 1, MPI_INT, MPI_MAX, comm_);
  if (any_changed) {
    long local_rows = n, global_rows = 0;
    MPI_Allreduce(&local_rows, &global_rows, 1, MPI_LONG, MPI_SUM, comm_);
    create_ksp(global_rows);
    solves_since_setup_ = 0;
    if (impl_->b) check(VecDestroy(&impl_->b), "VecDestroy");
    if (impl_->x) check(VecDestroy(&impl_->x), "VecDestroy");
    check(MatCreateVecs(A, &impl_->x, &impl_->b), "MatCreateVecs");
    impl_->rows = n;
  }
  if (singular && !symmetric_) {
    // row 0 keeps the pressure of its initial guess (the last step's):
    // solve_one sets b_0 = a_00 x_0, as MatZeroRows would with x and b
    const PetscInt zero = 0;
    check(MatZeroRows(A, owns_row_0 ? 1 : 0, &zero, a00, nullptr, nullptr), "MatZeroRows");
  }
  // keep the preconditioner (AMG hierarchy) of an earlier matrix while it
  // still works: HOSTS.md measured this halves the cost at +1 iteration
  const bool rebuild = solves_since_setup_ == 0 || solves_since_setup_ >= opt_.reuse_steps ||
                       last_iterations_ > iterations_after_setup_ + 2 + iterations_after_setup_ / 2;
  check(KSPSetReusePreconditioner(impl_->ksp, rebuild ? PETSC_FALSE : PETSC_TRUE),
        "KSPSetReusePreconditioner");
  if (rebuild) solves_since_setup_ = 0;
  if (singular && symmetric_) {
    // the preconditioner of a singular A would factor a singular coarse
    // matrix, and round-off there makes it indefinite (DIVERGED_INDEFINITE_PC
    // within tens of steps).  It is built from A with one row pinned
    // instead: A + a_00 e_0 e_0^T is positive definite, and CG still solves
    // A p = b on the range.
    Mat pinned;
    check(MatDuplicate(A, MAT_COPY_VALUES, &pinned), "MatDuplicate");
    if (owns_row_0) check(MatSetValue(pinned, 0, 0, a00, ADD_VALUES), "MatSetValue");
    check(MatAssemblyBegin(pinned, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    check(MatAssemblyEnd(pinned, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    check(KSPSetOperators(impl_->ksp, A, pinned), "KSPSetOperators");
    check(MatDestroy(&pinned), "MatDestroy");   // the KSP holds its reference
  } else {
    check(KSPSetOperators(impl_->ksp, A, A), "KSPSetOperators");
  }
  report.singular = singular_ = singular;
  report.assembly_seconds = MPI_Wtime() - t_start;
}

// One right-hand side with the operator of set_operator.
void PressureSolver::solve_one(const std::vector<double> &b, std::vector<double> &x,
                               SolveReport &report)
{
  const double t_start = MPI_Wtime();
  const int n = impl_->rows;
  PetscScalar *bp, *xp;
  check(VecGetArray(impl_->b, &bp), "VecGetArray");
  check(VecGetArray(impl_->x, &xp), "VecGetArray");
  for (int i = 0; i < n; ++i) {
    bp[i] = b[i];
    xp[i] = x[i];
  }
  check(VecRestoreArray(impl_->b, &bp), "VecRestoreArray");
  check(VecRestoreArray(impl_->x, &xp), "VecRestoreArray");

  if (singular_) {
    // done here, not left to KSPSolve: it projects the right-hand side with
    // the null space of the preconditioning matrix, which has none
    MatNullSpace constants = nullptr;
    check(MatNullSpaceCreate(comm_, PETSC_TRUE, 0, nullptr, &constants), "MatNullSpaceCreate");
    check(MatNullSpaceRemove(constants, impl_->b), "MatNullSpaceRemove");
    check(MatNullSpaceDestroy(&constants), "MatNullSpaceDestroy");
    PetscInt lo = 0;
    check(VecGetOwnershipRange(impl_->b, &lo, nullptr), "VecGetOwnershipRange");
    if (!symmetric_ && lo == 0 && n > 0) {
      const PetscInt zero = 0;
      check(VecSetValue(impl_->b, zero, a00_ * x[0], INSERT_VALUES), "VecSetValue");
    }
    check(VecAssemblyBegin(impl_->b), "VecAssemblyBegin");
    check(VecAssemblyEnd(impl_->b), "VecAssemblyEnd");
  }
  check(KSPSolve(impl_->ksp, impl_->b, impl_->x), "KSPSolve");

  report.solve_seconds = MPI_Wtime() - t_start;
  KSPConvergedReason reason;
  PetscInt its;
  PetscReal rnorm, bnorm;
  check(KSPGetConvergedReason(impl_->ksp, &reason), "KSPGetConvergedReason");
  check(KSPGetIterationNumber(impl_->ksp, &its), "KSPGetIterationNumber");
  check(KSPGetResidualNorm(impl_->ksp, &rnorm), "KSPGetResidualNorm");
  check(VecNorm(impl_->b, NORM_2, &bnorm), "VecNorm");
  report.reason = static_cast<int>(reason);
  report.reason_name = KSPConvergedReasons[reason];
  report.iterations = static_cast<int>(its);
  report.residual = bnorm > 0.0 ? rnorm / bnorm : rnorm;
  if (solves_since_setup_ == 0) iterations_after_setup_ = report.iterations;
  last_iterations_ = report.iterations;
  ++solves_since_setup_;
  if (reason < 0) report.diagnostics = explain_failure(reason, report.iterations);

  const PetscScalar *sol;
  check(VecGetArrayRead(impl_->x, &sol), "VecGetArrayRead");
  for (int i = 0; i < n; ++i) x[i] = sol[i];
  check(VecRestoreArrayRead(impl_->x, &sol), "VecRestoreArrayRead");
}

// The message of a failed solve: what the converged reason means, the
// residual history, the matrix, and the advice that follows from the reason.
std::string PressureSolver::explain_failure(int reason, int iterations) const
{
  const PetscReal *history = nullptr;
  PetscInt entries = 0;
  check(KSPGetResidualHistory(impl_->ksp, &history, &entries), "KSPGetResidualHistory");
  const double r0 = entries > 0 && history[0] > 0.0 ? history[0] : 1.0;
  // a residual whose lowest value in the second half of the history is not
  // well below the lowest of the first half has stagnated
  int lowest = 0, lowest_first = 0, lowest_late = static_cast<int>(entries / 2);
  for (int k = 0; k < entries; ++k) {
    if (history[k] < history[lowest]) lowest = k;
    if (k < entries / 2 && history[k] < history[lowest_first]) lowest_first = k;
    if (k >= entries / 2 && history[k] < history[lowest_late]) lowest_late = k;
  }
  const bool stagnated = entries > 10 && history[lowest_late] > 0.5 * history[lowest_first];
  char buf[1024];
  std::string text;
  if (entries > 0) {
    std::snprintf(buf, sizeof buf, "residual/initial %.2e at iteration %d, lowest %.2e at %d, "
                  "%.2e at the end", history[entries / 2] / r0, static_cast<int>(entries / 2),
                  history[lowest] / r0, lowest, history[entries - 1] / r0);
    text = buf;
  }

  PetscBool symmetric = PETSC_FALSE;
  PetscReal largest = 0.0;
  check(MatNorm(impl_->A, NORM_MAX, &largest), "MatNorm");
  check(MatIsSymmetric(impl_->A, 1e-12 * largest, &symmetric), "MatIsSymmetric");   // relative to the entries
  Vec d;
  check(MatCreateVecs(impl_->A, &d, nullptr), "MatCreateVecs");
  check(MatGetDiagonal(impl_->A, d), "MatGetDiagonal");
  PetscReal dmin = 0.0, dmax = 0.0;
  check(VecMin(d, nullptr, &dmin), "VecMin");
  check(VecMax(d, nullptr, &dmax), "VecMax");
  check(VecDestroy(&d), "VecDestroy");
  PetscInt global_rows = 0;
  check(MatGetSize(impl_->A, &global_rows, nullptr), "MatGetSize");
  std::snprintf(buf, sizeof buf, "; matrix: %ld rows, %s, diagonal in [%.3e, %.3e]%s",
                (long) global_rows, symmetric ? "symmetric" : "not symmetric", dmin, dmax,
                !singular_ ? "" : symmetric_ ? ", no free surface (constant null space removed)"
                                         : ", no free surface (mean removed, row 0 pinned)");
  text += buf;

  std::string advice;
  switch (reason) {
    case KSP_DIVERGED_ITS:
      if (stagnated)
        advice = "the residual stopped falling: the preconditioner does not suit this matrix "
                 "(try -mps_pc_type hypre, or -mps_ksp_type gmres), or particles are much closer "
                 "than l0 (see the Courant number; then reduce the timestep)";
      else
        advice = "the residual was still falling at the iteration limit " +
                 std::to_string(iterations) +
                 ": raise the limit (fix mps keyword max_iter, or -mps_ksp_max_it)";
      break;
    case KSP_DIVERGED_DTOL:
      advice = "the residual grew: the flow is diverging; reduce the timestep (fix mps cfl)";
      break;
    case KSP_DIVERGED_BREAKDOWN:
    case KSP_DIVERGED_BREAKDOWN_BICG:
      advice = "the Krylov method broke down; try -mps_ksp_type gmres";
      break;
    case KSP_DIVERGED_NONSYMMETRIC:
      advice = "CG was given a nonsymmetric matrix; use -mps_ksp_type bcgs or gmres";
      break;
    case KSP_DIVERGED_INDEFINITE_PC:
      advice = "the preconditioner is not positive definite; try -mps_pc_type hypre or jacobi";
      break;
    case KSP_DIVERGED_INDEFINITE_MAT:
      advice = "the matrix is not positive definite (a zero or negative diagonal: a particle with "
               "no neighbours, or a density contrast); use -mps_ksp_type bcgs or gmres";
      break;
    case KSP_DIVERGED_NANORINF:
      advice = "the matrix or the right-hand side holds a NaN or Inf: particle positions or "
               "velocities had already diverged; reduce the timestep";
      break;
    case KSP_DIVERGED_PC_FAILED:
      advice = "the preconditioner set-up failed (a zero pivot); try -mps_pc_type hypre or jacobi";
      break;
    default:
      advice = "rerun with -mps_ksp_monitor -mps_ksp_view to see the solver";
  }
  // the options of this instance (the viscous solve has its own prefix)
  const std::string ppe = "-mps_", own = "-" + opt_.prefix;
  for (size_t at = advice.find(ppe); own != ppe && at != std::string::npos;
       at = advice.find(ppe, at + own.size()))
    advice.replace(at, ppe.size(), own);
  return text + "; " + advice;
}

std::string PressureSolver::ksp_type() const
{
  KSPType t;
  check(KSPGetType(impl_->ksp, &t), "KSPGetType");
  return t ? t : "";
}

std::string PressureSolver::pc_type() const
{
  PC pc;
  PCType t;
  check(KSPGetPC(impl_->ksp, &pc), "KSPGetPC");
  check(PCGetType(pc, &t), "PCGetType");
  return t ? t : "";
}

}  // namespace mps
