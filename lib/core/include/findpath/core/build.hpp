// The check that a program and findpath's libraries were built alike, made where a library is
// first used: its entry points (Model's constructor, the plug-in's) take the caller's build word
// as a defaulted argument, so that it is evaluated in the caller's build, and compare it with
// their own, as Jolt's VerifyJoltVersionID does. A mismatch corrupts memory silently: Eigen's
// fixed-size types change their layout with the vector width, and its allocations their
// alignment (memory one side allocates, the other frees wrongly).
#pragma once

#include <Eigen/Core>
#include <string>

namespace findpath {

// Eigen's alignment (bytes) << 8 | the vector instructions the processor level allows (0 none,
// 1 SSE2, 2 AVX, 3 AVX-512); bits 4 to 7 are left to the plug-in's btScalar.
inline constexpr unsigned coreBuildWord() {
  unsigned vector = 0;
#if defined(__AVX512F__)
  vector = 3;
#elif defined(__AVX__)
  vector = 2;
#elif defined(__SSE2__)
  vector = 1;
#endif
  return (static_cast<unsigned>(EIGEN_MAX_STATIC_ALIGN_BYTES) << 8) | vector;
}

// Throws std::logic_error unless programBuild is libraryBuild: what `library` ("findpath::core",
// "findpath's plug-in") has, what the program has, and what to change.
void requireSameBuild(unsigned programBuild, unsigned libraryBuild, const std::string& library);

}  // namespace findpath
