// Parallel HDF5 snapshots of the particles plus an XDMF index for ParaView
// (doc/dump_mps_h5.rst).  No host header: the dump style packs its atoms into
// a Snapshot and calls write() on every rank.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mps {

// One rank's particles, contiguous; n may be 0.  Pointers may be null only
// when n == 0.
struct Snapshot {
  long n = 0;
  const double *x = nullptr;         // 3 per particle
  const double *v = nullptr;         // 3 per particle
  const double *pressure = nullptr;
  const double *density = nullptr;   // particle number density
  const int *type = nullptr;
  const int *surface = nullptr;      // 1 on the free surface, else 0
  const std::int64_t *id = nullptr;
  // hydrodynamic force on solid atoms (fix mps/solid), 3 per particle, zero
  // for the others; written when with_force, which must be the same on every rank
  bool with_force = false;
  const double *force = nullptr;
  // each particle's radius (ParaView's Point Gaussian scales by it) and its
  // body (molecule ID, 0 for none); written when with_bodies, the same on
  // every rank
  bool with_bodies = false;
  const double *radius = nullptr;
  const std::int64_t *body = nullptr;
};

// Writes /step_<N> groups into one HDF5 file and rewrites the companion
// .xdmf after each snapshot.  All calls are collective over comm.
class H5Writer {
 public:
  // The file is created (truncated) on the first write, so constructing a
  // writer never touches the disk.
  H5Writer(MPI_Comm comm, std::string h5_path);

  // Throws mps::Error naming the file and the fix when HDF5 or the XDMF
  // write fails.
  void write(std::int64_t step, double time, const Snapshot &local);

  const std::string &h5_path() const { return h5_path_; }
  const std::string &xdmf_path() const { return xdmf_path_; }

  // "run.h5" -> "run.xdmf"; other names get ".xdmf" appended.
  static std::string xdmf_path_for(const std::string &h5_path);

 private:
  struct Entry {
    std::int64_t step;
    double time;
    long long count;
    bool with_force;
    bool with_bodies;
  };
  void write_xdmf() const;

  MPI_Comm comm_;
  int rank_ = 0;
  std::string h5_path_, xdmf_path_;
  bool created_ = false;
  std::vector<Entry> entries_;   // every snapshot written so far, in order
};

}  // namespace mps
