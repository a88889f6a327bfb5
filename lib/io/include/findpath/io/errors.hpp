// What the io library throws besides ScenarioError (core): each names the file and the reason.
#pragma once

#include <stdexcept>

namespace findpath {

// A mesh file that cannot be used; the scenario reader turns it into a ScenarioError that names
// the field.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output that cannot be written: names the path and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace findpath
