#include "host/compat.h"

#include <cerrno>
#include <cmath>
#include <cstdarg>

#include "output.h"
#include "thermo.h"

#if defined(MPSDEM_HOST_LIGGGHTS)
namespace {
// Thermo::lostflag is private in LIGGGHTS; an explicit instantiation may
// name it (C++17 [temp.explicit]/14, as register_styles.cpp does for Modify)
struct LostFlagTag { using type = int LAMMPS_NS::Thermo::*; friend type member_of(LostFlagTag); };
template <class Tag, typename Tag::type Member> struct Grant {
  friend typename Tag::type member_of(Tag) { return Member; }
};
template struct Grant<LostFlagTag, &LAMMPS_NS::Thermo::lostflag>;
}  // namespace
#endif

namespace mpsdem {

LostAtoms lost_atoms(LAMMPS_NS::LAMMPS *lmp)
{
  LAMMPS_NS::Thermo *thermo = lmp->output ? lmp->output->thermo : nullptr;
  if (!thermo) return LostAtoms::ERROR;
#if defined(MPSDEM_HOST_LIGGGHTS)
  if (!thermo->modified) return LostAtoms::ERROR;
  // thermo.cpp's file-local enum {IGNORE, WARN, ERROR}
  const int flag = thermo->*member_of(LostFlagTag());
  return flag == 0 ? LostAtoms::IGNORE : flag == 1 ? LostAtoms::WARN : LostAtoms::ERROR;
#else
  const int flag = thermo->lostflag;
  return flag == LAMMPS_NS::Thermo::IGNORE ? LostAtoms::IGNORE
         : flag == LAMMPS_NS::Thermo::WARN ? LostAtoms::WARN : LostAtoms::ERROR;
#endif
}

std::string format(const char *fmt, ...)
{
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

double parse_double(LAMMPS_NS::Error *error, const char *keyword, const char *text)
{
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    mpsdem::fail_all(error, FLERR, format("keyword '%s' expects a number, got '%s'", keyword, text));
  return v;
}

int parse_int(LAMMPS_NS::Error *error, const char *keyword, const char *text)
{
  char *end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || v < -2147483647L || v > 2147483647L)
    mpsdem::fail_all(error, FLERR, format("keyword '%s' expects an integer, got '%s'", keyword, text));
  return static_cast<int>(v);
}

const double *restart_values(double **extra, int i, int nth, int &count)
{
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[i][m]);
  count = static_cast<int>(extra[i][m]) - 1;
  return &extra[i][m + 1];
}

int find_fix(LAMMPS_NS::Modify *modify, const char *id)
{
  // a fix being replaced (defined again with its ID) is already deleted
  // while its successor is constructed: its slot is null then
  for (int i = 0; i < modify->nfix; ++i)
    if (modify->fix[i] && std::strcmp(modify->fix[i]->id, id) == 0) return i;
  return -1;
}

void set_nonuniform_layout(LAMMPS_NS::Comm *comm)
{
#if defined(MPSDEM_HOST_LIGGGHTS)
  comm->uniform = 0;
#else
  comm->layout = LAMMPS_NS::Comm::LAYOUT_NONUNIFORM;
#endif
}

bool tiled_layout(LAMMPS_NS::Comm *comm)
{
#if defined(MPSDEM_HOST_LIGGGHTS)
  (void) comm;
  return false;
#else
  return comm->layout == LAMMPS_NS::Comm::LAYOUT_TILED;
#endif
}

void declare_moving_subdomains(LAMMPS_NS::Fix *fix)
{
#if defined(MPSDEM_HOST_LIGGGHTS)
  fix->box_change_domain = 1;
#else
  fix->box_change |= LAMMPS_NS::Fix::BOX_CHANGE_DOMAIN;
#endif
}

namespace {
std::string &failure_message()
{
  static std::string text;
  return text;
}
}  // namespace

void fail_all(LAMMPS_NS::Error *error, const char *file, int line, const std::string &msg)
{
  failure_message() = msg;
  error->all(file, line, failure_message().c_str());
  std::abort();   // not reached: the host exits
}

void fail_one(LAMMPS_NS::Error *error, const char *file, int line, const std::string &msg)
{
  failure_message() = msg;
  error->one(file, line, failure_message().c_str());
  std::abort();
}

}  // namespace mpsdem
