// libFuzzer target: the extended-XYZ reader (sim/io/snapshot.hpp) on arbitrary bytes.
//
// parse_xyz either returns a Snapshot or throws XyzError; anything else (another
// exception, a crash, a sanitizer report, memory beyond libFuzzer's limit for a small
// input) is a finding.  A snapshot that parses must format and parse back with the same
// beads.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "sim/io/snapshot.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "xyz_fuzz: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace magbeads::sim;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Snapshot s;
  try {
    s = parse_xyz(text, "fuzz.xyz");
  } catch (const XyzError&) {
    return 0;
  } catch (const std::exception& e) {
    finding(std::string("parse_xyz threw something other than XyzError: ") + e.what());
  }
  std::string again;
  try {
    again = format_xyz(s);
  } catch (const std::exception& e) {
    finding(std::string("a parsed snapshot does not format: ") + e.what());
  }
  try {
    const Snapshot t = parse_xyz(again, "again.xyz");
    if (t.pos != s.pos || t.vel != s.vel || t.omega != s.omega || t.force != s.force || t.fields != s.fields)
      finding("format_xyz(parse_xyz(x)) does not read back as the same beads");
  } catch (const XyzError& e) {
    finding(std::string("format_xyz output does not parse: ") + e.what());
  }
  return 0;
}
