// The check that a program and findpath's plug-in were built alike, made where the plug-in is
// first used (its constructors take buildWord() as a defaulted argument).
#pragma once

#include <LinearMath/btScalar.h>

#include "findpath/core/build.hpp"

namespace findpath {

// The core's build word with the size of btScalar (Bullet's precision) in bits 4 to 7.
inline constexpr unsigned buildWord() {
  return coreBuildWord() | (static_cast<unsigned>(sizeof(btScalar)) << 4);
}

// Throws std::logic_error, saying what differs and what to change, unless `programBuild` (the
// caller's buildWord()) is the plug-in's.
void requireSameBuild(unsigned programBuild);

}  // namespace findpath
