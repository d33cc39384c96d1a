#include "host/dump_mps_h5.h"

#include "host/fix_mps.h"
#include "host/fix_mps_solid.h"
#include "mps/error.h"

using namespace LAMMPS_NS;

namespace {
const char *const kSyntax = "dump ID group-ID mps/h5 N file.h5 [fix fix-ID]";
}

DumpMPSH5::DumpMPSH5(LAMMPS *lmp, int narg, char **arg) : Dump(lmp, narg, arg)
{
  // the base class's text buffer stays empty (write() is this style's own);
  // its size per atom is read by Dump::memory_usage, so give it one
  size_one = 0;
  if (narg < 5) error->all(FLERR, mpsdem::format("dump mps/h5 needs: %s", kSyntax).c_str());
  for (int iarg = 5; iarg < narg; iarg += 2) {
    if (std::strcmp(arg[iarg], "fix") == 0 && iarg + 1 < narg) {
      fix_id_ = arg[iarg + 1];
    } else {
      error->all(FLERR, mpsdem::format("dump mps/h5: unknown or incomplete keyword '%s'; the syntax is: %s",
                               arg[iarg], kSyntax).c_str());
    }
  }
  // the base class reads '%' and '*' as one file per rank / per step; all
  // snapshots of this style go into one file as /step_N groups
  if (std::strchr(filename, '%') || std::strchr(filename, '*'))
    error->all(FLERR, mpsdem::format("dump mps/h5: file name '%s' contains '%%' or '*'; this style writes "
                             "every snapshot of every rank into one HDF5 file, so give a plain "
                             "name such as snap.h5", filename).c_str());
  writer_.reset(new mps::H5Writer(world, filename));
}

DumpMPSH5::~DumpMPSH5() = default;

void DumpMPSH5::init_style()
{
  if (atom->tag_enable == 0)
    error->all(FLERR, "dump mps/h5 writes atom IDs, but atom IDs are off; remove 'atom_modify id no'");
  int ifix = -1;
  if (!fix_id_.empty()) {
    ifix = mpsdem::find_fix(modify, fix_id_.c_str());
    if (ifix < 0 || std::strcmp(modify->fix[ifix]->style, "mps") != 0)
      error->all(FLERR, mpsdem::format("dump mps/h5: '%s' is not the ID of a fix mps; give the ID of a "
                               "fix mps after the 'fix' keyword", fix_id_.c_str()).c_str());
  } else {
    for (int i = 0; i < modify->nfix && ifix < 0; ++i)
      if (std::strcmp(modify->fix[i]->style, "mps") == 0) ifix = i;
    if (ifix < 0)
      error->all(FLERR, "dump mps/h5 needs a fix mps for pressure, number density and free "
                        "surface, and there is none; define a fix mps before the first run");
  }
  fix_ = static_cast<FixMPS *>(modify->fix[ifix]);
}

void DumpMPSH5::write()
{
  if (!fix_) init_style();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  double **x = atom->x, **v = atom->v;
  const double *p = fix_->pressure(), *n = fix_->number_density(), *s = fix_->free_surface();

  x_.clear(); v_.clear(); pressure_.clear(); density_.clear();
  type_.clear(); surface_.clear(); id_.clear(); force_.clear(); radius_.clear(); body_.clear();
  const double half_l0 = 0.5 * fix_->l0();   // atoms without a radius
  const std::vector<FixMPSSolid *> &solids = fix_->solids();
  for (int i = 0; i < nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    for (int d = 0; d < 3; ++d) {
      x_.push_back(x[i][d]);
      v_.push_back(v[i][d]);
    }
    pressure_.push_back(p[i]);
    density_.push_back(n[i]);
    type_.push_back(atom->type[i]);
    surface_.push_back(s[i] > 0.5 ? 1 : 0);
    id_.push_back(static_cast<std::int64_t>(atom->tag[i]));
    radius_.push_back(atom->radius ? atom->radius[i] : half_l0);
    body_.push_back(atom->molecule ? static_cast<std::int64_t>(atom->molecule[i]) : 0);
    double f[3] = {0.0, 0.0, 0.0};
    for (const FixMPSSolid *s : solids)
      if (mask[i] & s->groupbit)
        for (int d = 0; d < 3; ++d) f[d] = s->hydro_force(i)[d];
    for (int d = 0; d < 3; ++d) force_.push_back(f[d]);
  }

  mps::Snapshot snap;
  snap.n = static_cast<long>(id_.size());
  snap.x = x_.data();
  snap.v = v_.data();
  snap.pressure = pressure_.data();
  snap.density = density_.data();
  snap.type = type_.data();
  snap.surface = surface_.data();
  snap.id = id_.data();
  snap.with_force = !solids.empty();   // the same fixes on every rank
  snap.force = force_.data();
  snap.with_bodies = true;
  snap.radius = radius_.data();
  snap.body = body_.data();

  const double time = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  try {
    writer_->write(static_cast<std::int64_t>(update->ntimestep), time, snap);
  } catch (const mps::Error &e) {
    const std::string msg = mpsdem::format("dump mps/h5 (step %ld): %s", (long) update->ntimestep, e.what());
    if (e.collective()) mpsdem::fail_all(error, FLERR, msg);
    mpsdem::fail_one(error, FLERR, msg);
  }
}
