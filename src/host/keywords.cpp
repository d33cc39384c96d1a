#include "host/keywords.h"

#include <cmath>
#include <cstring>

#include "host/compat.h"

namespace mpsdem {

void Keywords::add(const char *name, int values, Handler handler)
{
  entries_.push_back({name, values, std::move(handler)});
}

void Keywords::add_prefix(const char *prefix, std::function<int(int, char **)> handler)
{
  prefix_ = prefix;
  prefix_handler_ = std::move(handler);
}

void Keywords::fail(const std::string &msg) const
{
  fail_all(error_, FLERR, style_ + ": " + msg);
}

void Keywords::parse(int first, int narg, char **arg)
{
  int iarg = first;
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (!prefix_.empty() && std::strncmp(key, prefix_.c_str(), prefix_.size()) == 0) {
      iarg += prefix_handler_(narg - iarg, arg + iarg);
      continue;
    }
    const Entry *found = nullptr;
    for (const Entry &e : entries_)
      if (e.name == key) found = &e;
    if (!found) {
      std::string names;
      for (const Entry &e : entries_) names += (names.empty() ? "" : " ") + e.name;
      if (!prefix_.empty()) names += " " + prefix_ + "*";
      fail(format("unknown keyword '%s'; see the style's doc page for the keywords (%s)", key,
                  names.c_str()));
    }
    if (iarg + found->values >= narg)
      fail(format("keyword '%s' needs %d value(s)", key, found->values));
    found->handler(arg + iarg + 1);
    iarg += 1 + found->values;
  }
}

double Keywords::number(const char *key, const char *text) const
{
  return parse_double(error_, key, text);
}

int Keywords::integer(const char *key, const char *text) const
{
  return parse_int(error_, key, text);
}

double Keywords::in_range(const char *key, const char *text, double lo, double hi, bool lo_open,
                          bool hi_open, const char *hint) const
{
  const double v = number(key, text);
  const bool low = lo_open ? v <= lo : v < lo;
  const bool high = hi_open ? v >= hi : v > hi;
  if (low || high) {
    std::string range;
    if (std::isinf(hi)) range = format(lo_open ? "must be > %g" : "must be >= %g", lo);
    else range = format("must lie in %s%g, %g%s", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
    fail(format("%s %s%s%s", key, range.c_str(), *hint ? " " : "", hint));
  }
  return v;
}

bool Keywords::yes_no(const char *key, const char *text) const
{
  if (std::strcmp(text, "yes") == 0) return true;
  if (std::strcmp(text, "no") == 0) return false;
  fail(format("keyword '%s' takes yes or no, not '%s'", key, text));
}

int Keywords::choice(const char *key, const char *text, const std::vector<const char *> &choices,
                     const char *hint) const
{
  std::string list;
  for (size_t k = 0; k < choices.size(); ++k) {
    if (std::strcmp(text, choices[k]) == 0) return static_cast<int>(k);
    list += format("%s'%s'", k == 0 ? "" : k + 1 == choices.size() ? " or " : ", ", choices[k]);
  }
  fail(format("%s must be %s, not '%s'%s%s", key, list.c_str(), text, *hint ? "; " : "", hint));
}

}  // namespace mpsdem
