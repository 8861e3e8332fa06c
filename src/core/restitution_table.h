/* WETAGG: table of restitution coefficients between named materials, read from a
   potential file. No LAMMPS types, so the parser is unit-tested alone.

   File format (LAMMPS potential-file conventions): '#' starts a comment, the first
   line carries "DATE: ... UNITS: ... CONTRIBUTOR: ..."; every other non-blank line is
       material1 material2 e
   The table is symmetric: "a b e" also defines "b a". A pair defined twice with
   different values is an error. */

#ifndef WETAGG_CORE_RESTITUTION_TABLE_H
#define WETAGG_CORE_RESTITUTION_TABLE_H

#include <map>
#include <string>
#include <utility>

namespace wetagg {

class RestitutionTable {
 public:
  // Parses the whole text of a file; throws std::runtime_error naming the line.
  static RestitutionTable parse(const std::string &text);

  bool has(const std::string &a, const std::string &b) const;
  double get(const std::string &a, const std::string &b) const;    // throws if absent
  std::size_t size() const { return table_.size(); }

 private:
  static std::pair<std::string, std::string> key(const std::string &a, const std::string &b);
  std::map<std::pair<std::string, std::string>, double> table_;
};

// Checks that e lies in [0,1]; throws std::invalid_argument naming the value.
double checked_restitution(double e);

}    // namespace wetagg

#endif
