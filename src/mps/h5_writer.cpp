#include "mps/h5_writer.h"

#include <hdf5.h>

#include <cstdio>
#include <cstring>
#include <utility>

#include "mps/error.h"

namespace mps {

namespace {

// HDF5 prints its whole error stack to stderr by default; we report one
// message through mps::Error instead, so printing is off while we write.
class QuietHdf5 {
 public:
  QuietHdf5()
  {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void *data_ = nullptr;
};

herr_t innermost_error(unsigned n, const H5E_error2_t *err, void *out)
{
  if (n == 0 && err->desc) *static_cast<std::string *>(out) = err->desc;
  return 0;
}

// The most specific entry of HDF5's error stack, e.g. "unable to open file".
std::string hdf5_reason()
{
  std::string why;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, &why);
  return why.empty() ? std::string("unknown HDF5 error") : why;
}

// Closes an HDF5 handle on scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { if (id_ >= 0) close_(id_); }
  Handle(const Handle &) = delete;
  Handle &operator=(const Handle &) = delete;
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }
  // a failed collective call may leave other ranks elsewhere, and closing a
  // file is collective: on error the handle is dropped, not closed
  void abandon() { id_ = -1; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

std::string xml_escape(const std::string &s)
{
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base_name(const std::string &path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool ends_with(const std::string &s, const std::string &tail)
{
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

H5Writer::H5Writer(MPI_Comm comm, std::string h5_path)
    : comm_(comm), h5_path_(std::move(h5_path)), xdmf_path_(xdmf_path_for(h5_path_))
{
  MPI_Comm_rank(comm_, &rank_);
}

std::string H5Writer::xdmf_path_for(const std::string &h5_path)
{
  for (const char *ext : {".h5", ".hdf5", ".hdf"})
    if (ends_with(h5_path, ext)) return h5_path.substr(0, h5_path.size() - std::strlen(ext)) + ".xdmf";
  return h5_path + ".xdmf";
}

void H5Writer::write(std::int64_t step, double time, const Snapshot &local)
{
  QuietHdf5 quiet;
  const std::string where = "HDF5 dump file '" + h5_path_ + "'";
  auto fail = [&](const std::string &what, bool collective) {
    throw Error(where + ": " + what + " (" + hdf5_reason() + ")", collective);
  };

  // this rank's rows start after those of the lower ranks
  long long n = local.n, offset = 0, total = 0;
  MPI_Exscan(&n, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  if (rank_ == 0) offset = 0;
  MPI_Allreduce(&n, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_);

  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.ok() || H5Pset_fapl_mpio(fapl, comm_, MPI_INFO_NULL) < 0)
    fail("cannot set up MPI-IO file access; HDF5 must be the parallel (openmpi) build", true);

  // the first snapshot truncates, later ones append; the file is closed after
  // each snapshot so that it is complete whenever the run stops
  hid_t fid = created_ ? H5Fopen(h5_path_.c_str(), H5F_ACC_RDWR, fapl)
                       : H5Fcreate(h5_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  std::string open_reason = fid < 0 ? hdf5_reason() : std::string();
  int opened = fid >= 0, all_opened = 0;
  MPI_Allreduce(&opened, &all_opened, 1, MPI_INT, MPI_MIN, comm_);
  if (!all_opened)
    throw Error(where + ": cannot " + (created_ ? "reopen" : "create") + " it (" +
                    (open_reason.empty() ? std::string("failed on another rank") : open_reason) +
                    "); check that the directory exists and is writable, or give another "
                    "file name in the dump command",
                true);
  created_ = true;
  Handle file(fid, H5Fclose);

  try {
    const std::string name = "step_" + std::to_string(static_cast<long long>(step));
    // a snapshot of the same step again (e.g. after a second 'run 0') replaces the old one
    if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0 && H5Ldelete(file, name.c_str(), H5P_DEFAULT) < 0)
      fail("cannot replace group /" + name, false);
    Handle group(H5Gcreate2(file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!group.ok()) fail("cannot create group /" + name, false);

    // scalar attributes; metadata writes are collective with equal values
    auto attribute = [&](const char *attr, hid_t file_type, hid_t mem_type, const void *value) {
      Handle space(H5Screate(H5S_SCALAR), H5Sclose);
      Handle a(H5Acreate2(group, attr, file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
      if (!a.ok() || H5Awrite(a, mem_type, value) < 0)
        fail("cannot write attribute '" + std::string(attr) + "' of /" + name, false);
    };
    attribute("time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time);
    const std::int64_t step64 = step;
    attribute("step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step64);

    Handle dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
    if (!dxpl.ok() || H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE) < 0)
      fail("cannot set collective transfer", false);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    // every element is written, so skip the fill pass
    if (!dcpl.ok() || H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) < 0)
      fail("cannot set dataset properties", false);

    // rows [offset, offset + n) of a (total x cols) dataset, one collective write
    auto dataset = [&](const char *dset, hid_t file_type, hid_t mem_type, int cols, const void *data) {
      const int rank = cols > 1 ? 2 : 1;
      const hsize_t dims[2] = {static_cast<hsize_t>(total), static_cast<hsize_t>(cols)};
      Handle fspace(H5Screate_simple(rank, dims, nullptr), H5Sclose);
      Handle d(H5Dcreate2(group, dset, file_type, fspace, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose);
      if (!fspace.ok() || !d.ok()) fail("cannot create dataset /" + name + "/" + dset, false);
      if (total == 0) return;   // no storage to write to (same on every rank)

      const hsize_t start[2] = {static_cast<hsize_t>(offset), 0};
      const hsize_t count[2] = {static_cast<hsize_t>(n), static_cast<hsize_t>(cols)};
      const hsize_t one = 1;
      // a rank without particles still joins the collective write, selecting nothing
      Handle mspace(n > 0 ? H5Screate_simple(rank, count, nullptr) : H5Screate_simple(1, &one, nullptr),
                    H5Sclose);
      herr_t sel = 0;
      if (n > 0) {
        sel = H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
      } else if (H5Sselect_none(fspace) < 0 || H5Sselect_none(mspace) < 0) {
        sel = -1;
      }
      const double dummy = 0.0;
      if (!mspace.ok() || sel < 0 ||
          H5Dwrite(d, mem_type, mspace, fspace, dxpl, n > 0 ? data : &dummy) < 0)
        fail("cannot write dataset /" + name + "/" + dset, false);
    };
    dataset("x", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3, local.x);
    dataset("v", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3, local.v);
    dataset("pressure", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, local.pressure);
    dataset("density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, local.density);
    dataset("type", H5T_STD_I32LE, H5T_NATIVE_INT, 1, local.type);
    dataset("surface", H5T_STD_I32LE, H5T_NATIVE_INT, 1, local.surface);
    dataset("id", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, local.id);
    if (local.with_force) dataset("hydro_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3, local.force);
    if (local.with_bodies) {
      dataset("radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, local.radius);
      dataset("body", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, local.body);
    }
    // one vertex cell per particle: the XDMF3 readers draw nothing for a
    // Polyvertex topology without connectivity
    std::vector<std::int64_t> vertices(static_cast<size_t>(n));
    for (long long k = 0; k < n; ++k) vertices[k] = offset + k;
    dataset("vertices", H5T_STD_I64LE, H5T_NATIVE_INT64, 1, vertices.data());
  } catch (const Error &) {
    file.abandon();
    throw;
  }
  if (H5Fclose(file) < 0) {
    file.abandon();
    fail("cannot close it after writing step " + std::to_string(static_cast<long long>(step)), false);
  }
  file.abandon();   // closed above

  // the index lists every snapshot; rank 0 writes it, everyone learns the outcome
  entries_.push_back({step, time, total, local.with_force, local.with_bodies});
  int ok = 1;
  if (rank_ == 0) {
    try {
      write_xdmf();
    } catch (const Error &) {
      ok = 0;
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm_);
  if (!ok)
    throw Error("XDMF index '" + xdmf_path_ + "': cannot write it; check that its directory is "
                "writable (the snapshots in '" + h5_path_ + "' are complete)",
                true);
}

// Written to a temporary file and renamed, so a reader never sees half an index.
void H5Writer::write_xdmf() const
{
  const std::string tmp = xdmf_path_ + ".tmp";
  std::FILE *fp = std::fopen(tmp.c_str(), "w");
  if (!fp) throw Error("cannot open " + tmp);
  // DataItem paths are relative to the .xdmf, which sits next to the .h5
  const std::string h5 = xml_escape(base_name(h5_path_));
  std::fprintf(fp, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                   "<Xdmf Version=\"2.0\">\n <Domain>\n"
                   "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (const Entry &e : entries_) {
    const std::string path = h5 + ":/step_" + std::to_string(static_cast<long long>(e.step));
    const long long N = e.count;
    // one vertex cell per particle, listed (both ParaView XDMF readers draw it)
    std::fprintf(fp,
                 "   <Grid Name=\"step_%lld\" GridType=\"Uniform\">\n"
                 "    <Time Value=\"%.17g\"/>\n"
                 "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%lld\" NodesPerElement=\"1\">\n"
                 "     <DataItem Dimensions=\"%lld\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">%s/vertices</DataItem>\n"
                 "    </Topology>\n"
                 "    <Geometry GeometryType=\"XYZ\">\n"
                 "     <DataItem Dimensions=\"%lld 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s/x</DataItem>\n"
                 "    </Geometry>\n",
                 static_cast<long long>(e.step), e.time, N, N, path.c_str(), N, path.c_str());
    std::fprintf(fp,
                 "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
                 "     <DataItem Dimensions=\"%lld 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s/v</DataItem>\n"
                 "    </Attribute>\n",
                 N, path.c_str());
    if (e.with_force)
      std::fprintf(fp,
                   "    <Attribute Name=\"hydro_force\" AttributeType=\"Vector\" Center=\"Node\">\n"
                   "     <DataItem Dimensions=\"%lld 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s/hydro_force</DataItem>\n"
                   "    </Attribute>\n",
                   N, path.c_str());
    const struct { const char *name, *number; int precision; } scalars[] = {
        {"pressure", "Float", 8}, {"density", "Float", 8}, {"type", "Int", 4},
        {"surface", "Int", 4}, {"id", "Int", 8}};
    const struct { const char *name, *number; int precision; } bodies[] = {
        {"radius", "Float", 8}, {"body", "Int", 8}};
    for (const auto &s : bodies)
      if (e.with_bodies)
        std::fprintf(fp,
                     "    <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                     "     <DataItem Dimensions=\"%lld\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">%s/%s</DataItem>\n"
                     "    </Attribute>\n",
                     s.name, N, s.number, s.precision, path.c_str(), s.name);
    for (const auto &s : scalars)
      std::fprintf(fp,
                   "    <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                   "     <DataItem Dimensions=\"%lld\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">%s/%s</DataItem>\n"
                   "    </Attribute>\n",
                   s.name, N, s.number, s.precision, path.c_str(), s.name);
    std::fprintf(fp, "   </Grid>\n");
  }
  std::fprintf(fp, "  </Grid>\n </Domain>\n</Xdmf>\n");
  const bool written = std::ferror(fp) == 0;
  if (std::fclose(fp) != 0 || !written || std::rename(tmp.c_str(), xdmf_path_.c_str()) != 0)
    throw Error("cannot write " + xdmf_path_);
}

}  // namespace mps
