// Keyword parsing of the package's styles: one table per style, each entry a
// keyword, its number of values and what it sets, so that every keyword's
// error names the keyword and its legal values in one place (STYLE.md).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class Error;
}

namespace mpsdem {

class Keywords {
 public:
  using Handler = std::function<void(char **values)>;

  // style: the name errors begin with, e.g. "fix mps"
  Keywords(LAMMPS_NS::Error *error, const char *style) : error_(error), style_(style) {}

  void add(const char *name, int values, Handler handler);
  // words starting with prefix (e.g. "-mps_") go to handler with the word
  // and, unless the next word is another option, its value; returns the
  // number of words taken
  void add_prefix(const char *prefix, std::function<int(int narg, char **arg)> handler);
  // parses arg[first .. narg); stops with an error naming the keyword
  void parse(int first, int narg, char **arg);

  // value checks with the keyword and the legal values in the message
  double number(const char *key, const char *text) const;
  int integer(const char *key, const char *text) const;
  // a number in [lo, hi] (open ends where lo_open / hi_open), else an error
  // saying "'key' must lie in ..." followed by hint
  double in_range(const char *key, const char *text, double lo, double hi, bool lo_open,
                  bool hi_open, const char *hint) const;
  bool yes_no(const char *key, const char *text) const;
  // index of text in choices, else an error listing them and hint
  int choice(const char *key, const char *text, const std::vector<const char *> &choices,
             const char *hint = "") const;
  [[noreturn]] void fail(const std::string &msg) const;

 private:
  struct Entry {
    std::string name;
    int values;
    Handler handler;
  };
  LAMMPS_NS::Error *error_;
  std::string style_;
  std::vector<Entry> entries_;
  std::string prefix_;
  std::function<int(int, char **)> prefix_handler_;
};

}  // namespace mpsdem
