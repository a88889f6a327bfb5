// A program compiled for another processor level than findpath (-march=x86-64, where findpath
// has x86-64-v3): Eigen's fixed-size types and allocations would not match. Each way in (the
// plug-in's steering of a world of one's own, a Model compiled from one's own scenario, a Bullet
// session of a Model) must refuse it with a message that says what to change, before anything
// is shared. Exits 0 if all three do.
#include <btBulletDynamicsCommon.h>

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include "findpath/core/model.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/physics/liapunov_steering.hpp"
#include "right_build.hpp"
#include "world.hpp"

namespace {

// Whether `use` throws findpath's refusal, naming -march and this build's 16-byte alignment.
bool refused(const char* what, const std::function<void()>& use) {
  try {
    use();
  } catch (const std::logic_error& e) {
    const std::string message = e.what();
    std::printf("%s: %s\n", what, message.c_str());
    return message.find("-march") != std::string::npos &&
           message.find("16 bytes") != std::string::npos;
  }
  std::printf("%s: accepted a program of another build\n", what);
  return false;
}

}  // namespace

int main() {
  OwnWorld own;
  const bool steering = refused("LiapunovSteering", [&] {
    findpath::LiapunovSteering s(own.world, findpath::SteeringParams{});
  });
  // Plain data made on this side (its Eigen members allocated and freed here); the Model must
  // refuse it before it keeps anything.
  findpath::Scenario sc;
  sc.name = "one";
  sc.duration = 1.0;
  sc.step = 0.01;
  sc.objects.resize(1);
  sc.objects[0].name = "A1";
  sc.objects[0].radius = 1.0;
  sc.objects[0].target = {"T1", Eigen::Vector3d(10, 0, 0), 2.0};
  const bool model = refused("Model", [&] { findpath::Model m(sc); });
  // A Model made with findpath's settings, handed to a session made with this build's.
  const findpath::Model* made = makeOneObjectModel();
  const bool session = refused(
      "BulletSession", [&] { findpath::BulletSession s(*made, findpath::BulletOptions{}); });
  destroyModel(made);
  return steering && model && session ? 0 : 1;
}
