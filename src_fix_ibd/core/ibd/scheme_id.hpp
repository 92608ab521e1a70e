// The time integration schemes by name (docs/integrators.md): the enum the library carries, and
// the user's words for them. A user's word is parsed once where it is read (the fix's `scheme`
// keyword, ibd-solo's --scheme); the table itself is integrators.cpp's (integrator.hpp).
#pragma once
#include <string>

namespace ibd {

// In the order of scheme_table() (scheme_table()[int(s)] is the entry of s).
enum class Scheme { Euler, EulerFct, Rkl2, Implicit, ImplicitBe, Trbdf2, Auto };

const char* scheme_name(Scheme scheme);  // the user's word for it ("implicit-be")
// The scheme named `name`; false for a name not in the table (the caller's message names its
// keyword and the value, with scheme_names()).
bool parse_scheme(const std::string& name, Scheme& out);
std::string scheme_names();  // "euler|..." for messages

}  // namespace ibd
