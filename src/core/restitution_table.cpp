#include "restitution_table.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace wetagg {

namespace {
std::string strip_comment(const std::string &line)
{
  const auto hash = line.find('#');
  return hash == std::string::npos ? line : line.substr(0, hash);
}

bool parse_number(const std::string &word, double &value)
{
  try {
    std::size_t used = 0;
    value = std::stod(word, &used);
    return used == word.size() && std::isfinite(value);
  } catch (const std::exception &) {
    return false;
  }
}
}    // namespace

double checked_restitution(double e)
{
  if (!(e >= 0.0 && e <= 1.0)) {
    std::ostringstream msg;
    msg << "restitution coefficient " << e << " is outside [0,1]";
    throw std::invalid_argument(msg.str());
  }
  return e;
}

std::pair<std::string, std::string> RestitutionTable::key(const std::string &a,
                                                          const std::string &b)
{
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

RestitutionTable RestitutionTable::parse(const std::string &text)
{
  RestitutionTable t;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream words(strip_comment(line));
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty()) continue;
    auto fail = [&](const std::string &why) {
      throw std::runtime_error("line " + std::to_string(lineno) + ": " + why + ": '" + line + "'");
    };
    if (w.size() != 3) fail("expected 'material1 material2 e'");
    double e = 0.0;
    if (!parse_number(w[2], e)) fail("restitution '" + w[2] + "' is not a number");
    try {
      checked_restitution(e);
    } catch (const std::invalid_argument &err) {
      fail(err.what());
    }
    const auto k = key(w[0], w[1]);
    const auto it = t.table_.find(k);
    if (it != t.table_.end() && it->second != e) fail("pair defined twice with different values");
    t.table_[k] = e;
  }
  return t;
}

bool RestitutionTable::has(const std::string &a, const std::string &b) const
{
  return table_.count(key(a, b)) != 0;
}

double RestitutionTable::get(const std::string &a, const std::string &b) const
{
  const auto it = table_.find(key(a, b));
  if (it == table_.end())
    throw std::out_of_range("no restitution coefficient for materials '" + a + "' and '" + b + "'");
  return it->second;
}

}    // namespace wetagg
