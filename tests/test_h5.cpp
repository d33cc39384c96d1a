// mps::H5Writer: snapshots read back with the HDF5 C API, and the XDMF index.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <mpi.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "mps/error.h"
#include "mps/h5_writer.h"

using namespace mps;

namespace {

// A fresh directory per test, removed afterwards; each MPI rank gets its own,
// as the writer runs on MPI_COMM_SELF in most tests.
struct TempDir {
  std::string path;
  TempDir()
  {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const std::string base = std::filesystem::temp_directory_path().string();
    std::string tmpl = base + "/mpsdem_h5_" + std::to_string(rank) + "_XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    const char *dir = mkdtemp(buf.data());
    EXPECT_NE(dir, nullptr);
    path = dir ? dir : base;
  }
  ~TempDir()
  {
    std::error_code ec;
    if (path != "/tmp") std::filesystem::remove_all(path, ec);
  }
};

std::string slurp(const std::string &path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// dims and contents of one dataset, converted to the requested memory type
template <class T>
std::vector<T> read_dataset(hid_t file, const std::string &path, hid_t mem_type,
                            std::vector<hsize_t> *dims_out = nullptr)
{
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  if (d < 0) return {};
  const hid_t space = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  hsize_t total = 1;
  for (hsize_t v : dims) total *= v;
  std::vector<T> out(total);
  if (total > 0) EXPECT_GE(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0);
  H5Sclose(space);
  H5Dclose(d);
  if (dims_out) *dims_out = dims;
  return out;
}

template <class T> T read_attribute(hid_t file, const std::string &group, const char *name, hid_t mem_type)
{
  T value{};
  const hid_t a = H5Aopen_by_name(file, group.c_str(), name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << group << "@" << name;
  if (a >= 0) {
    EXPECT_GE(H5Aread(a, mem_type, &value), 0);
    H5Aclose(a);
  }
  return value;
}

// a few particles whose every field depends on the particle and the step
struct Particles {
  std::vector<double> x, v, p, n;
  std::vector<int> type, surface;
  std::vector<std::int64_t> id;

  Particles(int count, int step)
  {
    for (int i = 0; i < count; ++i) {
      for (int d = 0; d < 3; ++d) {
        x.push_back(0.01 * i + d + 1e-3 * step);
        v.push_back(-0.5 * i + 0.1 * d - step);
      }
      p.push_back(1000.0 * i + step);
      n.push_back(6.5 + 0.01 * i);
      type.push_back(1 + i % 3);
      surface.push_back(i % 2);
      id.push_back(100 + 7 * i);
    }
  }
  Snapshot view() const
  {
    Snapshot s;
    s.n = static_cast<long>(id.size());
    s.x = x.data();
    s.v = v.data();
    s.pressure = p.data();
    s.density = n.data();
    s.type = type.data();
    s.surface = surface.data();
    s.id = id.data();
    return s;
  }
};

void expect_snapshot(hid_t file, long long step, double time, const Particles &ref)
{
  const std::string g = "/step_" + std::to_string(step);
  const std::size_t count = ref.id.size();
  EXPECT_DOUBLE_EQ(read_attribute<double>(file, g, "time", H5T_NATIVE_DOUBLE), time);
  EXPECT_EQ(read_attribute<std::int64_t>(file, g, "step", H5T_NATIVE_INT64), step);

  std::vector<hsize_t> dims;
  const auto x = read_dataset<double>(file, g + "/x", H5T_NATIVE_DOUBLE, &dims);
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[0], count);
  EXPECT_EQ(dims[1], 3u);
  EXPECT_EQ(x, ref.x);
  EXPECT_EQ(read_dataset<double>(file, g + "/v", H5T_NATIVE_DOUBLE, &dims), ref.v);
  EXPECT_EQ(dims.size(), 2u);
  EXPECT_EQ(read_dataset<double>(file, g + "/pressure", H5T_NATIVE_DOUBLE, &dims), ref.p);
  ASSERT_EQ(dims.size(), 1u);
  EXPECT_EQ(dims[0], count);
  EXPECT_EQ(read_dataset<double>(file, g + "/density", H5T_NATIVE_DOUBLE), ref.n);
  EXPECT_EQ(read_dataset<int>(file, g + "/type", H5T_NATIVE_INT), ref.type);
  EXPECT_EQ(read_dataset<int>(file, g + "/surface", H5T_NATIVE_INT), ref.surface);
  EXPECT_EQ(read_dataset<std::int64_t>(file, g + "/id", H5T_NATIVE_INT64), ref.id);
}

}  // namespace

TEST(H5Writer, XdmfNameFollowsTheH5Name)
{
  EXPECT_EQ(H5Writer::xdmf_path_for("out/snap.h5"), "out/snap.xdmf");
  EXPECT_EQ(H5Writer::xdmf_path_for("snap.hdf5"), "snap.xdmf");
  EXPECT_EQ(H5Writer::xdmf_path_for("snap"), "snap.xdmf");
}

TEST(H5Writer, TwoSnapshotsReadBack)
{
  const TempDir tmp;
  const std::string dir = tmp.path;
  const std::string h5 = dir + "/snap.h5";
  const Particles first(5, 0), second(7, 20);   // the count may change between snapshots
  {
    H5Writer writer(MPI_COMM_SELF, h5);
    writer.write(0, 0.0, first.view());
    writer.write(20, 0.02, second.view());
    EXPECT_EQ(writer.xdmf_path(), dir + "/snap.xdmf");
  }

  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  expect_snapshot(file, 0, 0.0, first);
  expect_snapshot(file, 20, 0.02, second);
  H5Fclose(file);

  const std::string xdmf = slurp(dir + "/snap.xdmf");
  EXPECT_NE(xdmf.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(xdmf.find("TopologyType=\"Polyvertex\" NumberOfElements=\"5\""), std::string::npos);
  EXPECT_NE(xdmf.find("TopologyType=\"Polyvertex\" NumberOfElements=\"7\""), std::string::npos);
  EXPECT_NE(xdmf.find("<Time Value=\"0\"/>"), std::string::npos);
  EXPECT_NE(xdmf.find("<Time Value=\"0.02"), std::string::npos);
  for (const char *field : {"x", "v", "pressure", "density", "type", "surface", "id"}) {
    EXPECT_NE(xdmf.find(std::string(">snap.h5:/step_0/") + field + "<"), std::string::npos) << field;
    EXPECT_NE(xdmf.find(std::string(">snap.h5:/step_20/") + field + "<"), std::string::npos) << field;
  }
  EXPECT_NE(xdmf.find("Name=\"velocity\" AttributeType=\"Vector\""), std::string::npos);
  EXPECT_NE(xdmf.find("Name=\"pressure\" AttributeType=\"Scalar\""), std::string::npos);
  EXPECT_EQ(access((dir + "/snap.xdmf.tmp").c_str(), F_OK), -1);   // renamed into place
}

TEST(H5Writer, EmptySnapshotAndRepeatedStep)
{
  const TempDir tmp;
  const std::string h5 = tmp.path + "/empty.h5";
  const Particles none(0, 0), some(3, 5);
  H5Writer writer(MPI_COMM_SELF, h5);
  writer.write(0, 0.0, none.view());
  writer.write(5, 0.5, Particles(2, 1).view());
  writer.write(5, 0.5, some.view());   // same step again replaces the group

  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  expect_snapshot(file, 0, 0.0, none);
  expect_snapshot(file, 5, 0.5, some);
  H5Fclose(file);
}

TEST(H5Writer, UncreatableFileNamesFileAndFix)
{
  H5Writer writer(MPI_COMM_SELF, "/nonexistent_mpsdem_dir/snap.h5");
  const Particles some(2, 0);
  try {
    writer.write(0, 0.0, some.view());
    FAIL() << "expected mps::Error";
  } catch (const Error &e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent_mpsdem_dir/snap.h5"), std::string::npos) << what;
    EXPECT_NE(what.find("writable"), std::string::npos) << what;
    EXPECT_TRUE(e.collective());
  }
}

// Rows follow rank order, and a rank without particles still takes part.
// Meaningful under mpirun -np 2 or more; on one rank it is a plain round trip.
TEST(H5Writer, WorldCommunicatorRowsFollowRankOrder)
{
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::unique_ptr<TempDir> tmp;   // rank 0 owns the shared directory
  char dir[256] = {0};
  if (rank == 0) {
    tmp.reset(new TempDir);
    std::snprintf(dir, sizeof dir, "%s", tmp->path.c_str());
  }
  MPI_Bcast(dir, sizeof dir, MPI_CHAR, 0, MPI_COMM_WORLD);
  const std::string h5 = std::string(dir) + "/world.h5";

  // rank r holds r == 1 ? 0 : r + 2 particles, ids offset by 1000 r
  auto count_of = [](int r) { return r == 1 ? 0 : r + 2; };
  Particles mine(count_of(rank), 3);
  for (auto &id : mine.id) id += 1000 * rank;
  H5Writer writer(MPI_COMM_WORLD, h5);
  writer.write(3, 0.3, mine.view());
  MPI_Barrier(MPI_COMM_WORLD);

  if (rank == 0) {
    Particles all(0, 3);
    for (int r = 0; r < size; ++r) {
      Particles part(count_of(r), 3);
      for (auto &id : part.id) id += 1000 * r;
      all.x.insert(all.x.end(), part.x.begin(), part.x.end());
      all.v.insert(all.v.end(), part.v.begin(), part.v.end());
      all.p.insert(all.p.end(), part.p.begin(), part.p.end());
      all.n.insert(all.n.end(), part.n.begin(), part.n.end());
      all.type.insert(all.type.end(), part.type.begin(), part.type.end());
      all.surface.insert(all.surface.end(), part.surface.begin(), part.surface.end());
      all.id.insert(all.id.end(), part.id.begin(), part.id.end());
    }
    const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(file, 0);   // no ASSERT: the other ranks wait at the barrier below
    if (file >= 0) {
      expect_snapshot(file, 3, 0.3, all);
      H5Fclose(file);
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
}
