// Number text shared by every layer that writes numbers for people: messages, reports,
// the generated C of `glparity state`.
#pragma once
#include <string>

namespace glp::fmt {

/// Shortest decimal text that reads back as the same float ("0.121568628", "1",
/// "1e-05"); "nan"/"inf"/"-inf" for non-finite values.
std::string floatText(float v);

/// printf-style "%.*g" of a double (non-finite as nan/inf).
std::string num(double v, int digits = 7);

/// printf-style text of a double with `printf_format` (one conversion, e.g. "%.3g");
/// non-finite as nan/inf.
std::string formatted(double v, const char* printf_format = "%.3g");

/// `s` made safe as one component of a dotted name (a case name, a user evaluator's id):
/// lower case, letters, digits, '_' and '-' kept, anything else '_'; "_" when empty.
std::string nameComponent(const std::string& s);

/// "(a, b, c)" with num().
std::string vecText(const double* v, int n, int digits = 7);

}  // namespace glp::fmt
