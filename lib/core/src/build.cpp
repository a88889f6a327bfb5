#include "findpath/core/build.hpp"

#include <stdexcept>

namespace findpath {

namespace {

std::string describeBuild(unsigned word) {
  static const char* vectors[] = {"no SSE2", "SSE2 (-march=x86-64)", "AVX (-march=x86-64-v3)",
                                  "AVX-512 (-march=x86-64-v4 or native)"};
  std::string out =
      "Eigen aligned to " + std::to_string(word >> 8) + " bytes with " + vectors[word & 3];
  if (const unsigned scalar = (word >> 4) & 15) {
    out += ", btScalar of " + std::to_string(scalar) + " bytes";
  }
  return out;
}

}  // namespace

void requireSameBuild(unsigned programBuild, unsigned libraryBuild, const std::string& library) {
  if (programBuild == libraryBuild) return;
  throw std::logic_error(
      "findpath: this program was compiled with other settings than " + library + ": it has " +
      describeBuild(libraryBuild) + ", this program " + describeBuild(programBuild) +
      "; Eigen's fixed-size types and allocations would not match and memory would be corrupted. "
      "Expected the code that includes findpath's headers compiled with findpath's -march "
      "(CMake: link findpath::physics or findpath::core, which carry it)" +
      ((libraryBuild >> 4) & 15 ? " and Bullet in double precision" : ""));
}

}  // namespace findpath
