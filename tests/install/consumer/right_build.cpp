// Compiled with findpath's own settings (the -march findpath::physics carries): a one-object
// Model made and destroyed on this side, for a part of the program built otherwise.
#include "right_build.hpp"

#include "findpath/core/model.hpp"

const findpath::Model* makeOneObjectModel() {
  findpath::Scenario sc;
  sc.name = "one";
  sc.duration = 1.0;
  sc.step = 0.01;
  findpath::ObjectSpec o;
  o.name = "A1";
  o.radius = 1.0;
  o.target.name = "T1";
  o.target.center = Eigen::Vector3d(10, 0, 0);
  o.target.radius = 2.0;
  sc.objects.push_back(o);
  return new findpath::Model(sc);
}

void destroyModel(const findpath::Model* model) {
  delete model;
}
