// dump mps/h5: parallel HDF5 snapshots with an XDMF index (doc/dump_mps_h5.rst).
#pragma once

#include "host/compat.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dump.h"
#include "mps/h5_writer.h"

namespace LAMMPS_NS {

class FixMPS;

class DumpMPSH5 : public Dump {
 public:
  DumpMPSH5(class LAMMPS *, int, char **);
  ~DumpMPSH5() override;
  // every rank writes its own rows collectively, instead of the base class's
  // gather to rank 0 and text output
  void write() override;

 protected:
  void init_style() override;
  void openfile() override {}   // the HDF5 writer opens its own file
  void write_header(bigint) override {}
  void pack(tagint *) override {}
  void write_data(int, double *) override {}

 private:
  std::string fix_id_;          // empty: the first fix mps
  FixMPS *fix_ = nullptr;
  std::unique_ptr<mps::H5Writer> writer_;

  // this rank's atoms of the dump group, packed contiguously
  std::vector<double> x_, v_, pressure_, density_;
  std::vector<int> type_, surface_;
  std::vector<std::int64_t> id_;
  std::vector<double> force_;   // hydrodynamic force of solid atoms (fix mps/solid)
  std::vector<double> radius_;
  std::vector<std::int64_t> body_;   // molecule ID, 0 without them
};

}  // namespace LAMMPS_NS
