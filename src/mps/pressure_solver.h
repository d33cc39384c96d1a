// The pressure Poisson equation as a distributed PETSc matrix (rows = local
// particles, global ids from MPI_Scan offsets) solved with KSP.  Options use
// the prefix "mps_", so -mps_ksp_type, -mps_pc_type, ... all work.  The
// implicit viscous term (viscous_solve.h) is a second instance with its own
// prefix ("mps_visc_") and several right-hand sides per matrix.
#pragma once

#include <mpi.h>
#include <string>
#include <vector>

namespace mps {

// Rows of this rank in compressed form with global column ids.
struct SparseRows {
  long first_row = 0;              // global id of local row 0
  std::vector<int> start{0};       // nrows + 1
  std::vector<long> column;        // global ids
  std::vector<double> value;
  std::vector<double> rhs;

  int rows() const { return static_cast<int>(start.size()) - 1; }
  void clear() { start.assign(1, 0); column.clear(); value.clear(); rhs.clear(); }
  void add(long col, double v) { column.push_back(col); value.push_back(v); }
  void end_row(double b) { rhs.push_back(b); start.push_back(static_cast<int>(column.size())); }
};

struct SolveReport {
  int iterations = 0;
  double residual = 0.0;   // final residual norm / norm of the right-hand side
  int reason = 0;          // PETSc KSPConvergedReason
  std::string reason_name;
  std::string diagnostics;   // filled when the solve failed: reason, residual history, advice
  // no row anchors the pressure (no free surface, no P = 0 wall, no SPP):
  // the pure-Neumann PPE, solved on the range of A (doc/theory.md,
  // "flows without a free surface"); the pressure is then defined up to a
  // constant
  bool singular = false;
  double assembly_seconds = 0.0;   // building the PETSc matrix and vectors
  double solve_seconds = 0.0;      // preconditioner setup and iterations
  bool converged() const { return reason > 0; }
};

// What a solver instance is set up with; the PPE's defaults.
struct SolverOptions {
  std::string prefix = "mps_";   // PETSc options prefix of the KSP and the matrix
  double rtol = 1e-6;
  int max_iterations = 2000;
  int reuse_steps = 0;
  long icc_below = 0;
  // preconditioner given by name (e.g. "jacobi"); empty: AMG, or ICC below
  // icc_below rows
  std::string pc;
};

class PressureSolver {
 public:
  // CG with algebraic multigrid by default (the standard-MPS matrix is SPD);
  // -mps_ksp_type / -mps_pc_type override both.
  // reuse_steps: keep the preconditioner for up to this many solves (0 = rebuild
  // every solve); it is rebuilt earlier when the iterations grow or the layout
  // changes.  icc_below: a PPE with fewer rows than this gets incomplete
  // Cholesky ICC(1) instead (block Jacobi with ICC(1) blocks on several
  // ranks): at a few thousand rows AMG's set-up costs more than the
  // iterations it saves (doc/performance.md); 0 = always AMG.
  PressureSolver(MPI_Comm comm, double rtol, int max_iterations, int reuse_steps = 0,
                 long icc_below = 0);
  PressureSolver(MPI_Comm comm, const SolverOptions &options);
  ~PressureSolver();
  PressureSolver(const PressureSolver &) = delete;
  PressureSolver &operator=(const PressureSolver &) = delete;

  // Solves A p = b; p holds the initial guess on entry (one value per row).
  SolveReport solve(const SparseRows &rows, std::vector<double> &p);

  // Solves A x_c = b_c for each right-hand side c with one matrix and one
  // preconditioner set-up (rows.rhs is not used); x[c] holds the initial
  // guess on entry.  The report sums the iterations and keeps the largest
  // residual; it holds the first failure if one fails (the rest not solved).
  SolveReport solve(const SparseRows &rows, const std::vector<const std::vector<double> *> &b,
                    const std::vector<std::vector<double> *> &x);

  // whether the next matrices are symmetric: CG if so, BiCGStab if not
  // (unless -mps_ksp_type says otherwise)
  void set_symmetric(bool symmetric);

  // the next solves' preconditioner, as SolverOptions::pc and icc_below give
  // it (a change builds a new KSP; -<prefix>pc_type still overrides it)
  void set_preconditioner(const std::string &pc, long icc_below);

  // the next solve sets the preconditioner up afresh, as a solve after a
  // restart must (a restart file cannot hold the AMG hierarchy), so a run
  // that writes a restart and the run resumed from it solve alike
  void reset_preconditioner() { solves_since_setup_ = 0; }

  std::string ksp_type() const;
  std::string pc_type() const;

 private:
  void create_ksp(long global_rows);
  bool anchored(const SparseRows &rows) const;
  void set_operator(const SparseRows &rows, SolveReport &report);
  void solve_one(const std::vector<double> &b, std::vector<double> &x, SolveReport &report);
  std::string explain_failure(int reason, int iterations) const;
  std::string option(const char *name) const { return "-" + opt_.prefix + name; }

  MPI_Comm comm_;
  SolverOptions opt_;
  int solves_since_setup_ = 0;
  int iterations_after_setup_ = 0;
  int last_iterations_ = 0;
  bool symmetric_ = true;
  bool singular_ = false;   // the null space the current matrix carries
  double a00_ = 0.0;        // singular nonsymmetric matrix: the pinned row's diagonal
  struct Impl;
  Impl *impl_;
};

}  // namespace mps
