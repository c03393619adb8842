#include "config/units.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "analysis/strings.hpp"
#include "nav/core/constants.hpp"

namespace navmc::app {
using analysis::trim;

namespace {

namespace u = nav::units;

struct UnitDef {
  const char* name;
  double scale;  // to SI
  Dim dim;
};

// Every unit name the parser knows; scales are the named constants of nav/core.
constexpr UnitDef kUnits[] = {
    // length
    {"m", 1.0, dims::length},
    {"km", 1e3, dims::length},
    {"cm", 1e-2, dims::length},
    {"mm", 1e-3, dims::length},
    {"um", 1e-6, dims::length},
    {"ft", 0.3048, dims::length},
    {"nmi", 1852.0, dims::length},
    // time
    {"s", 1.0, dims::time},
    {"sec", 1.0, dims::time},
    {"ms", 1e-3, dims::time},
    {"us", 1e-6, dims::time},
    {"min", u::minute, dims::time},
    {"h", u::hour, dims::time},
    {"hr", u::hour, dims::time},
    {"day", 24.0 * u::hour, dims::time},
    // frequency
    {"Hz", 1.0, dims::frequency},
    {"kHz", 1e3, dims::frequency},
    // angle
    {"rad", 1.0, dims::angle},
    {"mrad", u::mrad, dims::angle},
    {"urad", u::urad, dims::angle},
    {"deg", u::deg, dims::angle},
    {"arcmin", u::arcmin, dims::angle},
    {"arcsec", u::arcsec, dims::angle},
    // acceleration
    {"g", u::g0, dims::acceleration},
    {"mg", u::mg, dims::acceleration},
    {"ug", u::ug, dims::acceleration},
    {"Gal", 1e-2, dims::acceleration},
    {"mGal", 1e-5, dims::acceleration},
    // dimensionless
    {"ppm", u::ppm, dims::none},
    {"ppb", 1e-9, dims::none},
    {"%", 1e-2, dims::none},
    {"rpm", 2.0 * u::pi / 60.0, dims::angular_rate},
    {"knot", 1852.0 / 3600.0, dims::velocity},
    {"kn", 1852.0 / 3600.0, dims::velocity},
};

// Dimension exponents (doubled) stay within +-kMaxPower, so that no sum or
// product of them can overflow an int, however long the unit expression.
constexpr int kMaxPower = 4096;
Dim add(Dim a, Dim b) {
  for (const int x : {a.m2, a.s2, a.rad2, b.m2, b.s2, b.rad2})
    if (std::abs(x) > kMaxPower) throw UnitError("unit power out of range");
  return {a.m2 + b.m2, a.s2 + b.s2, a.rad2 + b.rad2};
}
Dim scale_dim(Dim a, double p) {
  auto sc = [&](int x) {
    const double v = x * p;
    if (!(std::abs(v) <= kMaxPower)) throw UnitError("unit power out of range");
    const long r = std::lround(v);
    if (std::abs(v - static_cast<double>(r)) > 1e-9) throw UnitError("unit power gives a fractional dimension");
    return static_cast<int>(r);
  };
  return {sc(a.m2), sc(a.s2), sc(a.rad2)};
}

struct Value {
  double scale = 1.0;
  Dim dim;
};

// Recursive-descent parser of unit expressions:
//   expr   := factor (('/' | '*' | ' ') factor)*
//   factor := atom ('^' number)?
//   atom   := name | 'sqrt' '(' expr ')' | '(' expr ')' | '1'
class UnitParser {
 public:
  explicit UnitParser(std::string_view s) : s_(s) {}
  Value parse() {
    Value v = expr();
    skip_ws();
    if (pos_ != s_.size()) throw UnitError("unexpected '" + std::string(s_.substr(pos_)) + "' in unit");
    return v;
  }

 private:
  void skip_ws() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool peek(char c) {
    skip_ws();
    return pos_ < s_.size() && s_[pos_] == c;
  }
  Value expr() {
    // Parentheses and sqrt( recurse: bound the depth (a stack overflow otherwise).
    if (++depth_ > kMaxDepth) throw UnitError("unit expression nested too deeply");
    Value v = factor();
    for (;;) {
      skip_ws();
      if (pos_ >= s_.size() || s_[pos_] == ')') {
        --depth_;
        return v;
      }
      char op = s_[pos_];
      if (op == '/' || op == '*' || op == '.') {
        ++pos_;
      } else {
        op = '*';  // juxtaposition "m s^-1"
      }
      const Value f = factor();
      if (op == '/') {
        v.scale /= f.scale;
        v.dim = add(v.dim, scale_dim(f.dim, -1.0));
      } else {
        v.scale *= f.scale;
        v.dim = add(v.dim, f.dim);
      }
    }
  }
  Value factor() {
    Value a = atom();
    if (peek('^')) {
      ++pos_;
      skip_ws();
      const char* begin = s_.data() + pos_;
      char* end = nullptr;
      const std::string rest(begin, s_.size() - pos_);
      const double p = std::strtod(rest.c_str(), &end);
      const std::size_t used = static_cast<std::size_t>(end - rest.c_str());
      if (used == 0) throw UnitError("expected a number after '^'");
      pos_ += used;
      a.scale = std::pow(a.scale, p);
      a.dim = scale_dim(a.dim, p);
    }
    return a;
  }
  Value atom() {
    skip_ws();
    if (pos_ >= s_.size()) throw UnitError("missing unit after operator");
    if (s_[pos_] == '(') {
      ++pos_;
      Value v = expr();
      if (!peek(')')) throw UnitError("missing ')' in unit");
      ++pos_;
      return v;
    }
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '%' ||
                                 s_[pos_] == '1'))
      ++pos_;
    const std::string_view name = s_.substr(start, pos_ - start);
    if (name.empty()) throw UnitError("unexpected '" + std::string(s_.substr(start)) + "' in unit");
    if (name == "1") return {};
    if (name == "sqrt") {
      if (!peek('(')) throw UnitError("expected '(' after sqrt");
      ++pos_;
      Value v = expr();
      if (!peek(')')) throw UnitError("missing ')' after sqrt(");
      ++pos_;
      return {std::sqrt(v.scale), scale_dim(v.dim, 0.5)};
    }
    for (const UnitDef& d : kUnits)
      if (name == d.name) return {d.scale, d.dim};
    throw UnitError("unknown unit '" + std::string(name) + "'");
  }

  static constexpr int kMaxDepth = 32;
  std::string_view s_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

std::string si_unit(const Dim& d) {
  if (d == dims::none) return "1";
  std::ostringstream num, den;
  bool any_num = false;
  auto part = [](std::ostringstream& os, const char* n, int twice) {
    if (twice == 1) {
      os << "sqrt(" << n << ")";
    } else {
      os << n;
      if (twice != 2) {
        os << "^" << twice / 2;
        if (twice % 2 != 0) os << ".5";
      }
    }
  };
  auto put = [&](const char* n, int twice) {
    if (twice > 0) {
      if (any_num) num << ' ';
      part(num, n, twice);
      any_num = true;
    } else if (twice < 0) {
      den << '/';
      part(den, n, -twice);
    }
  };
  put("rad", d.rad2);
  put("m", d.m2);
  put("s", d.s2);
  return (any_num ? num.str() : std::string("1")) + den.str();
}

Quantity parse_quantity(std::string_view text_in) {
  const std::string text(trim(text_in));
  if (text.empty()) throw UnitError("empty value");
  // number: strtod accepts inf/nan; refuse them explicitly below.
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  const std::size_t used = static_cast<std::size_t>(end - text.c_str());
  if (used == 0) throw UnitError("'" + text + "' is not a number with a unit");
  if (!std::isfinite(number)) throw UnitError("'" + text + "' is not finite");
  const std::string unit(trim(std::string_view(text).substr(used)));
  Quantity q;
  if (unit.empty()) {
    q.value = number;
    q.had_unit = false;
    return q;
  }
  const Value v = UnitParser(unit).parse();
  q.value = number * v.scale;
  q.dim = v.dim;
  q.had_unit = true;
  if (!std::isfinite(q.value)) throw UnitError("'" + text + "' overflows");
  return q;
}

double parse_quantity_as(std::string_view text, const Dim& expected) {
  const Quantity q = parse_quantity(text);
  if (!q.had_unit) return q.value;
  if (!(q.dim == expected)) {
    throw UnitError("'" + std::string(trim(text)) + "' has unit of " + si_unit(q.dim) + ", expected " + si_unit(expected));
  }
  return q.value;
}

std::string format_si(double value, const Dim& d) {
  std::ostringstream os;
  os.precision(10);
  os << value;
  if (!(d == dims::none)) os << ' ' << si_unit(d);
  return os.str();
}

}  // namespace navmc::app
