// A program compiled for another processor level than findpath's plug-in (-march=x86-64, where
// the plug-in has x86-64-v3): Eigen's fixed-size types would not match. The plug-in must refuse
// it with a message that says what to change, before anything is shared. Exits 0 if it does.
#include <btBulletDynamicsCommon.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "findpath/physics/liapunov_steering.hpp"
#include "world.hpp"

int main() {
  OwnWorld own;
  btDiscreteDynamicsWorld& world = own.world;
  try {
    findpath::LiapunovSteering steering(world, findpath::SteeringParams{});
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    return what.find("-march") != std::string::npos && what.find("16 bytes") != std::string::npos
               ? 0
               : 1;
  }
  std::printf("the plug-in accepted a program of another build\n");
  return 1;
}
